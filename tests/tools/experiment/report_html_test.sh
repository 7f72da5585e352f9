#!/usr/bin/env bash
# report.html (issue 21): the in-process experiment on the system tests' small bundle, with its
# plots (the robustness study off, to keep it short), made into one self-contained page by tools/experiment/report_html.sh, then rendered by
# headless Chromium (Debian's chromium): the DOM Chromium built holds the paper-comparison table
# and at least three embedded figures, each decoding as a PNG or GIF; a screenshot is taken and
# is a PNG of the window's size. Bad input is refused naming what is wrong.
# Usage: report_html_test.sh EXPERIMENT_BINARY BUNDLE_DIR
source "$(dirname "$0")/../../support/cli_test_prelude.sh"
bundle_dir="$2"
cd "$src"
[ -s "$bundle_dir/bundle/manifest.json" ] || fail "no small bundle in $bundle_dir (the system.bundle test makes it)"
chromium=$(command -v chromium || true)
[ -n "$chromium" ] || fail "chromium is missing (tools/install_deps.sh installs it)"

"$bin" --in-process --config "$bundle_dir/offline.yaml" --bundle "$bundle_dir/bundle" --out "$work/report" \
  --sampled 1 --audit 2 --oracle-grid 0 --no-ipopt --no-robustness >"$work/experiment.txt" 2>&1 \
  || { tail -n 20 "$work/experiment.txt"; fail "the in-process experiment failed"; }
tools/experiment/report_html.sh in-process --report "$work/report" --bundle "$bundle_dir/bundle" \
  >"$work/html.txt" 2>&1 || { cat "$work/html.txt"; fail "report_html.sh failed"; }
cat "$work/html.txt"
page="$work/report/report.html"
[ -s "$page" ] || fail "no report.html"
grep -q 'src="file:\|src="/' "$page" && fail "report.html is not self-contained: it links a local image"

# Chromium's DOM after loading the page (not the file as written).
flags=(--headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$work/chromium")
timeout 120 "$chromium" "${flags[@]}" --dump-dom "file://$page" >"$work/dom.html" 2>"$work/chromium.log" \
  || { tail -n 20 "$work/chromium.log"; fail "chromium --dump-dom failed"; }
grep -q '<table' "$work/dom.html" || fail "the rendered page has no table"
grep -q 'feasible K̄h' "$work/dom.html" || fail "the paper-comparison table (feasible K̄h) is not in the rendered page"
# A figure the run did not make (the robustness study was off) is named, not silently left out.
grep -q 'landings of perturbed onsets and held-out humans: not in this run' "$work/dom.html" \
  || fail "the missing robustness figure is not named in the page"
grep -o '<img [^>]*src="data:image/[a-z]*;base64,[A-Za-z0-9+/=]*"' "$work/dom.html" >"$work/images.txt" || true
images=$(wc -l <"$work/images.txt")
[ "$images" -ge 3 ] || fail "the rendered page embeds $images figures, expected at least 3"
decoded=0
sed -e 's/.*;base64,//' -e 's/"$//' "$work/images.txt" >"$work/images.b64"
while IFS= read -r data; do
  printf '%s' "$data" | base64 -d >"$work/image.bin" 2>/dev/null || fail "an embedded figure is not valid base64"
  magic=$(head -c 6 "$work/image.bin" | od -An -c | tr -d ' \n')
  case "$magic" in
    *PNG*|GIF8*) decoded=$((decoded + 1)) ;;
    *) fail "an embedded figure is neither PNG nor GIF (starts '$magic')" ;;
  esac
done <"$work/images.b64"
timeout 120 "$chromium" "${flags[@]}" --window-size=1280,2400 --screenshot="$work/shot.png" "file://$page" \
  >/dev/null 2>>"$work/chromium.log" || { tail -n 20 "$work/chromium.log"; fail "chromium --screenshot failed"; }
file "$work/shot.png" | grep -q "PNG image data, 1280 x 2400" || fail "the screenshot: $(file "$work/shot.png")"
[ "$(stat -c %s "$work/shot.png")" -gt 20000 ] || fail "the screenshot is nearly empty ($(stat -c %s "$work/shot.png") bytes)"

# Bad input, refused naming it.
out=$(tools/experiment/report_html.sh in-process --report "$work/nowhere" 2>&1) && fail "a missing report was accepted"
echo "$out" | grep -q "no report.md in '$work/nowhere'" || fail "the refusal does not name the folder: $out"
out=$(tools/experiment/report_html.sh --report "$work/report" 2>&1) && fail "no page kind was accepted"
echo "$out" | grep -q "in-process or dds" || fail "the refusal does not name the kinds: $out"
echo "[ measured ] report.html $(stat -c %s "$page") bytes, $images figures in the rendered DOM ($decoded decoded), screenshot $(stat -c %s "$work/shot.png") bytes"
echo "PASS: report.html"
