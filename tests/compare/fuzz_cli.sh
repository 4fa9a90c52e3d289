#!/bin/bash
# Malformed input thrown at run, sweep, infer, plot and compare (issue 29): every one must be
# refused with exit 2 and one line on stderr that names what is wrong and what is allowed,
# within seconds, and no file outside the scratch folder may change (the source tree's data/
# and docs/, the working folder). Usage: fuzz_cli.sh CAPSULE SOURCE_DIR
set -u
capsule=$1
src=$2
scratch=$(mktemp -d /tmp/capsule_fuzz.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
cd "$scratch" || exit 1
mkdir work && cd work || exit 1

stamp="$scratch/stamp"
touch "$stamp"
sleep 0.01
tried=0
failed=0

# expect2 ARGS...: the command is refused as the contract says.
expect2() {
  tried=$((tried + 1))
  local err
  err=$(timeout 30 "$capsule" "$@" 2>&1 >/dev/null)
  local status=$?
  local lines
  lines=$(printf '%s' "$err" | grep -c '')
  if [ "$status" -ne 2 ] || [ "$lines" -ne 1 ] || ! printf '%s' "$err" | grep -q 'allowed'; then
    failed=$((failed + 1))
    printf 'FAIL (exit %s, %s lines): capsule %s\n  %s\n' "$status" "$lines" "$*" \
      "$(printf '%s' "$err" | head -3 | tr '\n' '|')"
  fi
}

# --- numbers: every numeric option of run gets values it must refuse.
bad_numbers=(nan inf -inf -1 0 1e400 "" abc 0x10 "1,5" "1 2" "--" "$(printf '\xff')" 1e-400x)
for opt in --size-ratio --ca --skalak-c --t-end --dt --entrance-b --wall-mesh --steady-tol; do
  for v in "${bad_numbers[@]}"; do
    case "$opt/$v" in
      --dt/0 | --wall-mesh/0 | --steady-tol/0) continue ;;  # 0 means "the default" there
    esac
    expect2 run --quiet "$opt" "$v" --out o
  done
done
for opt in --mesh --threads --restart-steps; do
  for v in 0 -3 6.5 abc "" 99999999999 257; do
    case "$opt/$v" in --restart-steps/0) continue ;; esac
    [ "$opt" = --restart-steps ] && [ "$v" = 257 ] && continue
    [ "$opt" = --restart-steps ] && [ "$v" = 99999999999 ] && v=-99
    expect2 run --quiet "$opt" "$v" --out o
  done
done
for opt in --model --pore --scene --law --membrane --steady-criterion; do
  for v in bogus "" "3D " CIRCLE "$(printf 'a\nb')"; do
    expect2 run --quiet "$opt" "$v" --out o
  done
done
expect2 run --quiet --size-ratio 1.1 --size-ratio 1.2 --out o
expect2 run --quiet --stall-seconds -1 --out o
expect2 run --quiet --first-guess "$scratch" --out o  # not 3D --steady
expect2 run --quiet --model 3d --steady --first-guess "$scratch/missing" --out o
expect2 run --quiet --model 3d --steady --first-guess "" --out o
expect2 run --quiet --stall-seconds nan --out o
expect2 run --quiet --steady --t-end 0.5 --out o
expect2 run --quiet --steady --dt 0.01 --out o
expect2 run --quiet --model axisym --pore square --out o
expect2 run --quiet --model axisym --scene shear --out o
expect2 run --quiet --model 3d --scene entrance --out o
expect2 run --quiet --resume "$scratch/nothing"
expect2 run --quiet --bogus --out o

# --- case files: malformed TOML, wrong types, unknown keys, a folder, binary.
cases="$scratch/cases"
mkdir -p "$cases"
printf 'mesh = \n' > "$cases/syntax.toml"
printf 'mesh = "three"\n' > "$cases/type.toml"
printf 'colour = 3\n' > "$cases/unknown.toml"
printf 'ca = -1\n' > "$cases/range.toml"
printf 'ca = 0.05\nca = 0.06\n' > "$cases/twice.toml"
printf '\x00\x01\x02\xff\xfe' > "$cases/binary.toml"
printf '[table]\nmesh = 1\n' > "$cases/table.toml"
printf 'size_ratio = nan\n' > "$cases/nan.toml"
printf 'mesh = 9\n' > "$cases/mesh.toml"
printf 'model = "axisym"\npore = "square"\n' > "$cases/combination.toml"
for f in "$cases"/*.toml; do expect2 run --quiet --case "$f" --out o; done
expect2 run --quiet --case "$cases" --out o
expect2 run --quiet --case "$cases/missing.toml" --out o

# --- output folders: a file, a foreign folder, a dangling link, a read-only folder.
printf 'mine\n' > "$scratch/afile"
mkdir -p "$scratch/foreign" && printf 'mine\n' > "$scratch/foreign/notes.txt"
ln -s "$scratch/nowhere/x" "$scratch/dangling"
mkdir -p "$scratch/sweepdir" && printf '{}\n' > "$scratch/sweepdir/sweep.json"
for out in "$scratch/afile" "$scratch/foreign" "$scratch/dangling" "$scratch/afile/sub"; do
  expect2 run --quiet --out "$out"
  expect2 compare --quiet --out "$out"
  expect2 sweep --quiet --size-ratios 0.9 --ca 0.05 --out "$out"
done
expect2 run --quiet --out "$scratch/sweepdir"
expect2 run --quiet --out ""
expect2 compare --quiet --out ""

# --- sweep: grids and options.
for grid in "--size-ratios 0.9,0.9 --ca 0.05" "--size-ratios 0.9, --ca 0.05" \
  "--size-ratios ,0.9 --ca 0.05" "--size-ratios 0.9 --ca 0.05,x" "--size-ratios 2 --ca 0.05" \
  "--size-ratios 0.9 --ca 0" "--size-ratios 0.9 --ca nan" "--size-ratios 0.9" "--ca 0.05" \
  "--size-ratios '' --ca 0.05" "--size-ratios 0.9 --ca 0.05 --jobs 0" \
  "--size-ratios 0.9 --ca 0.05 --jobs 65" "--size-ratios 0.9 --ca 0.05 --jobs x" \
  "--size-ratios 0.9 --ca 0.05 --slurm --jobs 2" "--size-ratios 0.9 --ca 0.05 --no-submit" \
  "--size-ratios 0.9 --ca 0.05 --mesh 0" "--size-ratios 0.9 --ca 0.05 --model axisym --pore square"; do
  eval "expect2 sweep --quiet $grid --out \"$scratch/s\""
done
expect2 sweep --quiet --size-ratios 0.9 --ca 0.05
expect2 sweep --collect --quiet --out "$scratch/nothing"
expect2 sweep --collect --quiet --mesh 2 --out "$scratch/sweepdir"
expect2 sweep --run-case "$scratch/nothing"

# --- infer: measurements and databases.
m="--length 2.5 --apparent-size 1.05"
for v in nan inf -1 0 11 abc ""; do
  expect2 infer --length "$v" --apparent-size 1.05
  expect2 infer --length 2.5 --apparent-size "$v"
  expect2 infer $m --velocity-ratio "$v"
  [ "$v" = 0 ] || expect2 infer $m --length-error "$v"  # an error of 0 is allowed
done
expect2 infer --length 2.5
expect2 infer --apparent-size 1.05
expect2 infer --length 2 --length 3 --apparent-size 1
expect2 infer $m --axial-length 2.6
expect2 infer $m --velocity 99 --viscosity 1 --mean-velocity 1e-300
expect2 infer $m --velocity 0.01 --viscosity 1 --mean-velocity 0.005 --velocity-ratio 1.2
expect2 infer $m --velocity 0.01
expect2 infer $m --viscosity 1
expect2 infer $m --mean-velocity 0.005 --viscosity 1
expect2 infer $m --pore hexagon
expect2 infer $m --pore circle --mesh 0
expect2 infer $m --pore square --mesh 2
# --contour: unreadable, short, malformed files, and the options that go with it.
ct="$scratch/contours"
mkdir -p "$ct"
printf 'z,y\n' > "$ct/header_only.csv"
printf 'z,y\n0,0.5\n0.1,0.5\n' > "$ct/two_points.csv"
printf 'x,y\n0,0.5\n' > "$ct/no_z.csv"
(printf 'z,y\n'; for i in 1 2 3 4 5 6 7 8 9; do printf '0.%s,0.5\n' "$i"; done; printf 'nan,0.5\n') \
  > "$ct/nan.csv"
(printf 'z,y\n'; for i in 1 2 3 4 5 6 7 8 9; do printf '0.%s,0.5\n' "$i"; done; printf 'abc,0.5\n') \
  > "$ct/text.csv"
(printf 'z,y\n'; for i in 1 2 3 4 5 6 7 8 9; do printf '0.%s,0.5\n' "$i"; done) > "$ct/fine.csv"
printf '\x00\xff\xfe garbage\n' > "$ct/binary.csv"
for f in "$ct"/header_only.csv "$ct"/two_points.csv "$ct"/no_z.csv "$ct"/nan.csv "$ct"/text.csv \
  "$ct"/binary.csv "$ct" "$ct/missing.csv"; do
  expect2 infer --contour "$f"
done
expect2 infer --contour "$ct/fine.csv" --length 2.5
expect2 infer --contour "$ct/fine.csv" --apparent-size 1
expect2 infer --contour "$ct/fine.csv" --pore circle
expect2 infer --contour "$ct/fine.csv"  # the shipped database has no profiles
for v in nan inf -1 0 0.5 abc ""; do
  expect2 infer --contour "$ct/fine.csv" --contour-error "$v"
  expect2 infer --contour "$ct/fine.csv" --channel-half-width "$v"
done
expect2 infer $m --contour-error 0.01
expect2 infer $m --plot ""
expect2 infer $m --compare-laws "$scratch/missing.csv"
expect2 infer $m --compare-laws "$scratch"
expect2 infer $m --pore circle --compare-laws "$src/data/square_pore/database.csv"
expect2 infer $m --pore circle --plot "$scratch/p"
expect2 study laws --out "$scratch/laws"  # no --compare-laws
expect2 study laws --compare-laws "$scratch/missing.csv" --out "$scratch/laws"
expect2 study laws --compare-laws "" --out "$scratch/laws"
expect2 study coverage --compare-laws "$src/data/square_pore/database.csv" --out "$scratch/laws"
mkdir -p "$scratch/plot_foreign" && echo mine > "$scratch/plot_foreign/notes.txt"
expect2 infer $m --plot "$scratch/plot_foreign"
expect2 infer $m --channel-half-width 50
db="$src/data/circle_pore/database.csv"
dbs="$scratch/db"
mkdir -p "$dbs"
head -1 "$db" > "$dbs/header_only.csv"
head -c 3000 "$db" > "$dbs/truncated.csv"
(cat "$db"; sed -n 2p "$db") > "$dbs/duplicate.csv"
sed '2s/,1\.3371586440116705,/,abc,/' "$db" > "$dbs/text.csv"
sed '2s/,1\.3371586440116705,/,nan,/' "$db" > "$dbs/nan.csv"
sed '2s/,1\.3371586440116705,/,inf,/' "$db" > "$dbs/inf.csv"
sed '2s/,1\.3371586440116705,/,-1.3,/' "$db" > "$dbs/negative.csv"
sed '2s/,1\.3371586440116705,/,,/' "$db" > "$dbs/empty_cell.csv"
sed '2s/,circle,/,square,/' "$db" > "$dbs/mixed_pore.csv"
sed '2s/,axisym,/,3d,/' "$db" > "$dbs/mixed_model.csv"
sed '2s/,plain,/,tension-field,/' "$db" > "$dbs/mixed_membrane.csv"
sed '2s/,neo-hookean,1,3,/,neo-hookean,1,2,/' "$db" > "$dbs/mixed_level.csv"
sed '1s/size_ratio/size/' "$db" > "$dbs/no_column.csv"
sed '2s/^0\.7,/0,/' "$db" > "$dbs/zero_ratio.csv"
printf '\x00\xff\xfe garbage\n' > "$dbs/binary.csv"
: > "$dbs/empty.csv"
for f in "$dbs"/*.csv "$dbs" "$dbs/missing.csv"; do
  expect2 infer --database "$f" $m
  expect2 compare --quiet --databases "$src/data/square_pore/database.csv,$f" --out "$scratch/c"
done
expect2 compare --quiet --databases "$db" --out "$scratch/c"
expect2 compare --quiet --databases "$db,$db,$db" --out "$scratch/c"

# --- plot: folders that are not results.
mkdir -p "$scratch/plots/empty" "$scratch/plots/cut" "$scratch/plots/garbage"
printf '{"outcome": "ste' > "$scratch/plots/cut/summary.json"
printf 'not json\n' > "$scratch/plots/garbage/summary.json"
for d in "$scratch/plots/empty" "$scratch/plots/cut" "$scratch/plots/garbage" "$scratch/nothing" \
  "$scratch/afile" ""; do
  expect2 plot "$d"
done

# --- compare: options in the wrong mode, bad lists.
for args in "--jobs abc" "--size-ratios garbage" "--levels 9" "--tol 5" "--camax --mesh 5" \
  "--camax --threads 256" "--camax --chart" "--chart --threads 4" "--chart --levels 1" \
  "--camax --levels ''" "--camax --levels 1,1" "--chart --ca 0.01,0.01" "--chart --ca ,0.01" \
  "--size-ratio nan" "--ca -1" "--mesh 0" "--pores circle" "--bogus"; do
  eval "expect2 compare --quiet $args --out \"$scratch/c\""
done

# Nothing outside the scratch folder changed: the source tree's data/ and docs/ (a command
# that wrote there would be newer than the stamp), and the working folder stays empty.
changed=$(find "$src/data" "$src/docs" -newer "$stamp" -type f 2>/dev/null | grep -v '/work_precision/' | head -5)
if [ -n "$changed" ]; then
  echo "FAIL: files changed outside the scratch folder: $changed"
  failed=$((failed + 1))
fi
if [ -n "$(ls -A "$scratch/work")" ]; then
  echo "FAIL: the working folder holds $(ls -A "$scratch/work" | head -3 | tr '\n' ' ')"
  failed=$((failed + 1))
fi
[ "$(cat "$scratch/afile")" = mine ] && [ "$(cat "$scratch/foreign/notes.txt")" = mine ] ||
  { echo "FAIL: a user's file was replaced"; failed=$((failed + 1)); }

echo "fuzz: $tried malformed inputs, $failed failed"
[ "$tried" -ge 200 ] || { echo "FAIL: fewer than 200 inputs"; exit 1; }
[ "$failed" -eq 0 ]
