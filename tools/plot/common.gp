# Shared settings for the biped plots, loaded by the other scripts (load dir."common.gp").
#
# raster_terminal: pngcairo when this gnuplot has it, else the libgd png terminal.
# LegColours: set linetypes 1-3 to the colour index written in column 3 of frames.dat
#   (1 prosthesis leg, 2 intact leg, 3 torso).

raster_terminal = (strstrt(GPVAL_TERMINALS, " pngcairo ") > 0) ? "pngcairo" : "png"

prosthesis_colour = "#d62728"   # red
intact_colour = "#1f77b4"       # blue
torso_colour = "#303030"        # dark grey

LegColours = "set linetype 1 lc rgb prosthesis_colour lw 2; " . \
             "set linetype 2 lc rgb intact_colour lw 2; " . \
             "set linetype 3 lc rgb torso_colour lw 2.5"
