<?xml version="1.0" encoding="UTF-8"?>
<!--
  TRIP-RTD DDS profiles for Fast DDS 2.9 (see README.md next to this file).

  Network rule (DESIGN.md §5): every participant is created from a named profile here;
  none is marked is_default_profile, so nothing silently falls back to Fast DDS's built-in
  default (UDP multicast discovery out of every interface, plus SHM).

  Participant profiles:  loopback_udp (THE DEFAULT), shm.
  Endpoint QoS profiles: reliable_keep_last, best_effort_sensor, health (each defined for
                         data_writer and data_reader under the same name).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 bound to the loopback interface only. -->
      <transport_descriptor>
        <transport_id>triprtd_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- An initial peer without a port expands to the SPDP unicast ports of participant
             ids 0 .. maxInitialPeersRange-1 (port = 7400 + 250 * domain + 10 + 2 * id).
             Default 4; 32 covers the ~16 participants of one deployment with room for the
             ids that stay taken while a killed process's port is not yet reused. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <!-- Shared memory: same host only, no sockets. -->
      <transport_descriptor>
        <transport_id>triprtd_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- THE DEFAULT. UDPv4 on 127.0.0.1, discovery by unicast to the initial peers: no
         multicast locator anywhere, so nothing leaves the host and no IGMP joins happen. -->
    <participant profile_name="loopback_udp">
      <rtps>
        <userTransports>
          <transport_id>triprtd_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <!-- A participant answers a newcomer only with its next periodic announcement
               (measured on Fast DDS 2.9.1: up to the period late), so the period bounds how
               long a restarted service waits to be discovered. 1 s instead of 3 s costs a
               few hundred small loopback datagrams per second; a participant that vanishes
               without saying goodbye is dropped after the lease, 10 s instead of 20 s. -->
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <!-- Giving a unicast metatraffic locator stops Fast DDS from adding its default
               multicast one (239.255.0.1); the port is left to Fast DDS (domain, id). -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <!-- Without initial peers Fast DDS would announce to the multicast metatraffic list. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>

    <!-- Shared memory only: discovery and data through /dev/shm segments (fastrtps_*), which
         a participant removes when deleted; `fastdds shm clean` removes a killed one's. -->
    <participant profile_name="shm">
      <rtps>
        <userTransports>
          <transport_id>triprtd_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <!-- As loopback_udp. -->
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Requests, results, commands, torques, events: every sample matters, the newest 8 per
         instance are kept. Data sharing off on every profile: the participant's transport is
         then the only path (what the profile says is what is measured), and no extra
         /dev/shm segments appear. Instance limits fit ≤ 32 keyed producers (PlanResult is
         keyed by worker); Fast DDS's default max_instances is 10. -->
    <data_writer profile_name="reliable_keep_last">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="reliable_keep_last">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>

    <!-- KneeCommand from the arbiter: reliable_keep_last, but the writer keeps its last 8 for
         late joiners (TRANSIENT_LOCAL). A volatile reader drops what a writer sends before the
         reader has matched it and never asks again, so a freshly (re)started arbiter's first
         commands were lost to readers still matching it (seen in the fault test). Readers that
         must not miss one (the simulator, the fault bridge) use the reader profile of this name;
         the tracker stays volatile, so volatile writers (replay, tests) still reach it. -->
    <data_writer profile_name="reliable_transient_local">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="reliable_transient_local">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>

    <!-- SensorState and KneeTorque in lockstep: one sample per 1 ms control tick, every one
         awaited. Keep last 1024, so a reader that lost a datagram (the recorder, descheduled on
         a busy machine) still finds it in the writer's history when the next heartbeat makes it
         ask: with keep last 8 it was gone first (6 of 703 780 torques lost, measured). The
         heartbeat stays Fast DDS's default: 5 ms heartbeats with this depth made the tracker and
         the recorder retransmit to each other at full CPU once the machine was loaded. -->
    <data_writer profile_name="reliable_stream">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="reliable_stream">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>

    <!-- SensorState: only the newest state is worth anything; a lost sample is replaced by
         the next tick's rather than retransmitted. -->
    <data_writer profile_name="best_effort_sensor">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="best_effort_sensor">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>

    <!-- Health: a monitor that starts late still gets every service's latest state
         (transient local), one sample per (service, instance). -->
    <data_writer profile_name="health">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="health">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>
    <!-- Recorder (services/recorder): keep every sample until the recorder has taken it, so
         nothing is lost under load; a full reader history makes the writers retransmit rather
         than drop. Volatile: it matches volatile and transient-local writers alike. -->
    <data_reader profile_name="record_reliable">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>131072</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2048</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="record_best_effort">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>131072</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2048</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>

    <!-- Replay (tools/replay): keep every sample and block the writer while its history is
         full, so "as fast as possible" never overwrites a sample a reader has not acknowledged.
         Health is replayed transient local to match the services' Health readers. -->
    <data_writer profile_name="replay_volatile">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>10</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <!-- A full history blocks write() until readers acknowledge: heartbeat often, so
           acknowledgements come back within milliseconds rather than the default 3 s. -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>10000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="replay_transient_local">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>10</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <!-- A full history blocks write() until readers acknowledge: heartbeat often, so
           acknowledgements come back within milliseconds rather than the default 3 s. -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>10000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
