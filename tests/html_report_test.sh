#!/usr/bin/env bash
# rths report's index.html in a real browser (headless Chromium): the page renders to a PNG, every
# figure on it loaded (the page's own count, data-images-loaded = data-images), the tables are
# there; and a results file whose study name and controller label were set by hand (h5py) to
# markup renders that markup as text, never as elements.
#   html_report_test.sh RTHS PYTHON
set -euo pipefail
rths=$1
python=$2
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "html report test: chromium not found (apt-get install chromium)"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
render() {  # $1: page; prints the DOM after the page's load handlers ran
  "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --allow-file-access-from-files \
    --virtual-time-budget=20000 --dump-dom "file://$1" 2>/dev/null
}
# The DOM once the page's load handler has run (it sets data-images): a headless Chromium under a
# loaded machine now and then dumps the page before that (seen once in CI), so up to 3 renders.
render_loaded() {
  local dom=""
  for attempt in 1 2 3; do
    dom=$(render "$1")
    if [[ "$dom" == *'data-images='* ]]; then break; fi
    echo "html report test: render $attempt of $1 ended before the page's load handler ran" >&2
  done
  printf '%s' "$dom"
}
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; fi; }
# contains TEXT PART: PART is in TEXT. (Not `printf | grep -q`: grep stops reading at its match,
# and under pipefail the writer's broken pipe would fail a check whose text it found.)
contains() { [[ "$1" == *"$2"* ]]; }

cat > s.toml <<TOML
name = "html"
seed = 3
samples = 5
cases = [1, 3]
motions = ["el-centro"]
output = "s.h5"
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
TOML
"$rths" run s.toml --progress none 2>/dev/null
"$rths" report s.h5 --out report --bootstrap 20 2>/dev/null
check "index.html written" "[ -f report/index.html ]"
dom=$(render_loaded "$dir/report/index.html")
images=$(printf '%s' "$dom" | grep -o 'data-images="[0-9]*"' | head -n1 | grep -o '[0-9]*' || echo 0)
loaded=$(printf '%s' "$dom" | grep -o 'data-images-loaded="[0-9]*"' | head -n1 | grep -o '[0-9]*' || echo -1)
pngs=$(ls report/figures/*.png | wc -l)
check "the page has every figure ($images images, $pngs PNG files)" "[ '$images' -eq '$pngs' ] && [ '$pngs' -gt 0 ]"
check "every figure loaded ($loaded of $images)" "[ '$loaded' -eq '$images' ]"
tables=$(printf '%s' "$dom" | grep -o '<table>' | wc -l)
check "the tables are there ($tables)" "[ '$tables' -ge 2 ]"
check "the statistics caption is there" "contains \"\$dom\" 'J statistics per controller, case and motion'"
check "the study text is there" "contains \"\$dom\" 'type = \"smc\"'"
# The page opens on the comparison: its first heading, the ranking, the outcomes and the ranked
# criterion's box plots before the first collapsed section; the full statistics inside one.
first_h2=$(printf '%s' "$dom" | grep -o '<h2>[^<]*</h2>' | head -n1)
check "the first section is the comparison ($first_h2)" "contains \"\$first_h2\" 'Comparison of the controllers: J4 ranked by mean'"
lead=$(printf '%s' "$dom" | sed -n '1,/<details>/p')
check "the ranking, the outcomes and box_J4 come before the collapsed sections" \
  "contains \"\$lead\" 'Ranking by mean of J4' && contains \"\$lead\" 'Run outcomes per controller' && contains \"\$lead\" 'figures/box_J4.png'"
details=$(printf '%s' "$dom" | grep -o '<details>' | wc -l)
check "the statistics, sensitivity, figures and study file are collapsed ($details sections)" "[ '$details' -ge 4 ]"
check "the statistics are inside a collapsed section" "! contains \"\$lead\" 'J statistics per controller, case and motion'"
"$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --allow-file-access-from-files \
  --virtual-time-budget=20000 --window-size=1280,4000 --screenshot="$dir/page.png" "file://$dir/report/index.html" \
  >/dev/null 2>&1 || true
check "the page renders to a PNG" "[ -s page.png ] && [ \$(stat -c %s page.png) -gt 20000 ]"
# Every link to a figure names a file that exists; with the PDFs gone (a plotting script that
# writes PNG alone), the page links none.
links_exist() {  # $1: report folder; prints the links whose file is missing
  grep -o 'href="figures/[^"]*"' "$1/index.html" | sed 's/^href="//; s/"$//' | while read -r link; do
    file=$("$python" -c 'import sys, urllib.parse; print(urllib.parse.unquote(sys.argv[1]))' "$link")
    [ -e "$1/$file" ] || echo "$link"
  done
}
missing=$(links_exist report)
pdfs=$(grep -o 'href="figures/[^"]*\.pdf"' report/index.html | wc -l)
check "every figure link names a file that exists (missing: $missing)" "[ -z '$missing' ] && [ '$pdfs' -eq '$pngs' ]"
cp -r report nopdf && rm nopdf/figures/*.pdf
"$rths" report s.h5 --out nopdf --bootstrap 20 --no-figures 2>/dev/null
check "without PDFs the page links none" "[ -z \"\$(links_exist nopdf)\" ] && ! grep -q '\.pdf\"' nopdf/index.html"
# A moved page without its figures says so.
mkdir moved && cp report/index.html moved/
moved=$(render_loaded "$dir/moved/index.html")
check "a page without its figures says they did not load" "contains \"\$moved\" 'figures did not load'"

# Markup in a results file is text on the page.
evil='<img src=x onerror=alert(1)>'
"$python" - "$evil" <<'PY'
import sys, h5py, numpy as np
evil = sys.argv[1]
with h5py.File("s.h5", "r+") as f:  # the string types rths writes: fixed-length attributes
    f.attrs["study_name"] = np.bytes_(evil)
    labels = [c.decode() if isinstance(c, bytes) else c for c in f["index/controllers"][()]]
    labels[labels.index("SMC")] = evil
    old = f["index/controllers"]
    attrs, kw = dict(old.attrs), dict(chunks=old.chunks, compression=old.compression, fletcher32=old.fletcher32)
    del f["index/controllers"]
    width = max(len(l.encode()) for l in labels)
    utf8 = h5py.string_dtype("utf-8", width)
    d = f.create_dataset("index/controllers", data=np.array([l.encode() for l in labels], dtype=utf8), **kw)
    for k, v in attrs.items():
        d.attrs[k] = v
    f.move("runs/SMC", "runs/" + evil)
PY
"$rths" report s.h5 --out evil --bootstrap 20 --no-figures
edom=$(render_loaded "$dir/evil/index.html")
check "the markup is shown as text" "contains \"\$edom\" '&lt;img src=x onerror=alert(1)&gt;'"
check "no element came from the file" "! contains \"\$edom\" '<img src=\"x\"'"
check "no image at all on a page without figures" "contains \"\$edom\" 'data-images=\"0\"'"
[ "$fail" -eq 0 ] && echo "html report: all checks passed"
exit "$fail"
