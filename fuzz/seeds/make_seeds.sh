#!/usr/bin/env bash
# Builds the seed corpora of every fuzz target into DIR (default /tmp/gaitkit-fuzz-seeds)
# from the repository's test data (the C3D files: tests/data/c3d and the corpus
# tests/data/c3d-corpus, BTKData samples).
# Run from the repository root: bash fuzz/seeds/make_seeds.sh [DIR]
set -euo pipefail
S=${1:-/tmp/gaitkit-fuzz-seeds}
rm -rf "$S"
mkdir -p "$S"/{c3d,legs_csv,kinematics_csv,study_toml,criteria_toml,postures_toml}
# C3D: every file's first 12 KiB (header + parameter section), the small files whole, and
# each Intel capture shrunk to the frames of its first gait cycle (fuzz/seeds/shrink_c3d.py).
for f in tests/data/c3d/*.c3d tests/data/c3d-corpus/*.[cC]3[dD]; do
  [ -s "$f" ] || continue
  b=$(basename "$f")
  head -c 12288 "$f" > "$S/c3d/head-$b"
  [ "$(stat -c %s "$f")" -le 100000 ] && cp "$f" "$S/c3d/whole-$b"
  python3 fuzz/seeds/shrink_c3d.py "$f" "$S/c3d/shrunk-$b" 4 >/dev/null 2>&1 || rm -f "$S/c3d/shrunk-$b"
done
# Drop shrunk seeds over 256 KiB (-max_len of the runs).
find "$S/c3d" -size +256k -delete
# CSV: the legs tables whole, the kinematics tables' first 409 rows (four trials).
for d in tests/data/analyze_fixture tests/data/cohort_small tests/data/study_designs data/sample data/sample-paired; do
  n=$(basename "$d")
  cp "$d/legs.csv" "$S/legs_csv/$n.csv"
  head -n 410 "$d/kinematics.csv" > "$S/kinematics_csv/$n.csv"
done
sed 's/$/\r/' tests/data/cohort_small/legs.csv > "$S/legs_csv/crlf.csv"
# TOML: the shipped studies and postures, the criteria example of docs/criteria.md.
cp data/studies/*.toml tests/data/study_designs/*.toml "$S/study_toml/"
cp data/postures.toml "$S/postures_toml/data.toml"
awk '/```toml/{f=1;next}/```/{if(f){exit}}f' docs/criteria.md > "$S/criteria_toml/doc.toml"
printf 'preset = "none"\n[diagnosis]\nenabled = true\ninclude = ["hemiplegia"]\n' > "$S/criteria_toml/none.toml"
printf 'preset = "brunner2008"\n[botox]\nmonths = 3\n' > "$S/criteria_toml/preset.toml"
echo "seeds in $S:"; du -sh "$S"/*
