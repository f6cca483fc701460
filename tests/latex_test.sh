#!/usr/bin/env bash
# Every LaTeX output rths writes compiles as it is: `rths summary --format latex` (alone, with
# --compare and --threshold), `rths sensitivity --format latex`, and the .tex tables of
# `rths report` for a results file and a tuning file. Each is \input into a plain portrait
# \documentclass{article} that loads the packages its first line names ("% requires: ...");
# pdflatex must report no error, no Overfull \hbox and no "Float too large", and the PDF's text
# (pdftotext) must hold no markup ("\", "$", "{", "}") and the labels as written.
# Usage: latex_test.sh RTHS_EXECUTABLE
set -euo pipefail
rths=$1
for tool in pdflatex pdftotext; do
  command -v "$tool" > /dev/null || { echo "latex test: $tool missing (scripts/install-deps.sh installs TeX Live and poppler-utils)" >&2; exit 1; }
done
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT; echo "latex test: working in $work"
cd "$work"

# 4 cases x 4 motions x 3 controllers, one label with LaTeX specials in it.
cat > grid.toml <<'TOML'
name = "latex_grid"
seed = 3
samples = 10
cases = [1, 2, 3, 4]
motions = ["el-centro", "kobe", "morgan-hill", "chirp"]
output = "grid.h5"
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
[controllers."PI_P+soft"]
type = "pi-p"
kp = 1.2
TOML
cat > saltelli.toml <<'TOML'
name = "latex_saltelli"
seed = 4
samples = 8
method = "saltelli"
cases = [1]
motions = ["el-centro"]
output = "saltelli.h5"
[controllers.PI-P]
type = "pi-p"
TOML
cat > tune.toml <<'TOML'
name = "latex_tune"
seed = 5
samples = 3
cases = [1]
motions = ["el-centro"]
output = "tune-runs.h5"
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
[tune]
controller = "PI-P"
objective = "p95(J4)"
budget = 8
validation_samples = 4
constraints = ["min(force_margin) >= 0.2", "max(J4) <= 40"]  # the widest validation table
[tune.parameters.kp]
lower = 1.0
upper = 6.0
[reliability]
failure = ["not-ok"]
samples_per_level = 100
max_levels = 2
TOML
# At a study's scale (1,000 plants: p-values far below any test's precision, intervals narrow
# enough for two decimals) with the widest numbers seen (Kobe and the chirp on cases 1 and 3:
# J4 differences of -41, exact p-values marked e where few pairs finished ok): the paired
# comparison must still fit the page (it was 17 pt too wide).
cat > scale.toml <<'TOML'
name = "latex_scale"
seed = 6
samples = 1000
cases = [1, 3]
motions = ["kobe", "chirp"]
output = "scale.h5"
[controllers.SMC]
type = "smc"
[controllers.PI-P]
type = "pi-p"
TOML
"$rths" run scale.toml --progress none > /dev/null
"$rths" run grid.toml --progress none > /dev/null
# Reliability tables: a Monte Carlo (intervals) and a design point (the points' table).
for method in monte-carlo form; do
  cat > "rel-$method.toml" <<TOML
name = "latex_reliability_$method"
seed = 5
samples = 0
cases = [1, 3]
motions = ["el-centro"]
output = "rel.h5"
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
[reliability]
failure = ["not-ok", "J4 > 40"]
method = "$method"
samples = 200
budget = 30
TOML
  "$rths" reliability "rel-$method.toml" --progress none --output "rel-$method.h5" > /dev/null 2>&1 ||
    { echo "latex test: rths reliability rel-$method.toml failed" >&2; exit 1; }
done
"$rths" run saltelli.toml --progress none > /dev/null
"$rths" tune tune.toml --progress none --output tune.h5 > /dev/null

mkdir tex
"$rths" summary grid.h5 --format latex > tex/summary.tex
"$rths" summary grid.h5 --format latex --compare SMC,PI_P+soft --threshold J4=10 --threshold J1=5 > tex/summary-compare-threshold.tex
"$rths" summary scale.h5 --format latex --compare SMC,PI-P --threshold J4=10 > tex/summary-scale-compare.tex
"$rths" summary scale.h5 --format latex --rank J4 > tex/summary-scale-rank.tex
"$rths" summary grid.h5 --format latex --rank force_margin --rank-by p95 > tex/summary-rank-margin.tex
"$rths" sensitivity saltelli.h5 --format latex --bootstrap 50 > tex/sensitivity-saltelli.tex
"$rths" summary rel-monte-carlo.h5 --format latex > tex/reliability-monte-carlo.tex
"$rths" summary rel-form.h5 --format latex > tex/reliability-form.tex
"$rths" sensitivity grid.h5 --format latex --bootstrap 50 > tex/sensitivity-grid.tex
# The report's tables (its figures are the analysis tests' business: --no-figures).
"$rths" report grid.h5 --out report-grid --bootstrap 20 --no-figures > /dev/null 2>&1 || { echo "latex test: rths report grid.h5 failed" >&2; exit 1; }
"$rths" report tune.h5 --out report-tune --no-figures > /dev/null 2>&1 || { echo "latex test: rths report tune.h5 failed" >&2; exit 1; }
for f in report-grid/*.tex; do cp "$f" "tex/report-grid-$(basename "$f")"; done
for f in report-tune/*.tex; do cp "$f" "tex/report-tune-$(basename "$f")"; done

failed=0
checked=0
for tex in tex/*.tex; do
  name=$(basename "$tex" .tex)
  first=$(head -n 1 "$tex")
  case "$first" in
    "% requires: "*) packages=${first#% requires: } ;;
    *) echo "FAIL $name: first line is not '% requires: ...': $first"; failed=$((failed + 1)); continue ;;
  esac
  dir="doc-$name"
  mkdir "$dir"
  cp "$tex" "$dir/table.tex"
  printf '\\documentclass{article}\n\\usepackage{%s}\n\\begin{document}\n\\input{table}\n\\end{document}\n' "$packages" > "$dir/doc.tex"
  # A second pass only where the first asks for one (labels or references), as latexmk does.
  if ! (cd "$dir" && pdflatex -interaction=nonstopmode -halt-on-error doc.tex > /dev/null 2>&1 &&
        { ! grep -q 'Rerun to get' doc.log || pdflatex -interaction=nonstopmode -halt-on-error doc.tex > /dev/null 2>&1; }); then
    echo "FAIL $name: pdflatex error:"; grep -A3 '^!' "$dir/doc.log" | head -n 8; failed=$((failed + 1)); continue
  fi
  problems=$(grep -E 'Overfull \\hbox|Float too large|LaTeX Warning: (Reference|Label)' "$dir/doc.log" || true)
  if [ -n "$problems" ]; then echo "FAIL $name:"; echo "$problems" | head -n 5; failed=$((failed + 1)); continue; fi
  pdftotext "$dir/doc.pdf" "$dir/doc.txt"
  # (¡ and ¿ are what OT1 text fonts draw for an unescaped < and >.)
  markup=$(grep -nE '[\\${}]|¡|¿|textsuperscript|textbackslash' "$dir/doc.txt" || true)
  if [ -n "$markup" ]; then echo "FAIL $name: markup in the PDF's text:"; echo "$markup" | head -n 5; failed=$((failed + 1)); continue; fi
  echo "ok   $name ($(pdfinfo "$dir/doc.pdf" 2>/dev/null | awk '/^Pages/ {print $2}') pages, packages: $packages)"
  checked=$((checked + 1))
done
# The labels as written, and ± as a symbol.
# (OT1, LaTeX's default font encoding, draws \_ as a rule, which pdftotext reads as a space.)
grep -qE 'PI[_ ]P\+soft' doc-summary/doc.txt || { echo "FAIL summary: the label PI_P+soft is not in the PDF's text"; failed=$((failed + 1)); }
grep -q '±' doc-summary/doc.txt || { echo "FAIL summary: no ± in the PDF's text"; failed=$((failed + 1)); }
[ "$checked" -ge 7 ] || { echo "FAIL: only $checked LaTeX files checked"; failed=$((failed + 1)); }
echo "latex test: $checked compiled cleanly, $failed failed"
[ "$failed" -eq 0 ]
