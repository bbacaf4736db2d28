#!/usr/bin/env bash
# Mutation check: plants each small bug of scripts/mutations.txt, one at a time, in a scratch
# copy of the tree, rebuilds incrementally, runs the test suite (ctest, stopping at the first
# failure, with a time limit per mutant) and reports which mutants the suite did not catch.
#
#   bash scripts/mutate.sh              the full list
#   bash scripts/mutate.sh --subset     the entries marked "subset: yes" (CI; ~6 min on 2 cores)
#   bash scripts/mutate.sh --only ID    one entry (repeatable)
#   bash scripts/mutate.sh --check      only check that every entry's text is in its file
#   ... --tests REGEX                   run only the tests matching REGEX (ctest -R), e.g. to
#                                       see which mutants one group of tests catches
#
# Environment: QUADSIM_MUTATE_DIR (scratch folder; default /tmp/quadsim-mutate-<uid>-<hash of
# this checkout>), QUADSIM_MUTATE_TIMEOUT (s per mutant's test run, default 300),
# QUADSIM_MUTATE_MIN_SCORE (%, default 90: the full run fails below it; --subset and --only
# fail on any survivor), JOBS (default nproc).
#
# The working tree is never modified: the tree (git-tracked and untracked-not-ignored files)
# is copied to $QUADSIM_MUTATE_DIR/src, built in $QUADSIM_MUTATE_DIR/src/build-mutate (ccache
# when installed), and every mutant is planted and reverted there only; the trap reverts the
# planted file on any exit, so an interrupted run leaves even the scratch copy clean.
#
# List format (scripts/mutations.txt): blocks separated by blank lines, '#' comments.
#   id: a-short-name
#   file: path/in/the/repo.cc
#   find: the exact text (one line; must occur exactly once in the file)
#   replace: its replacement (one line; may be empty)
#   subset: yes                  (optional: part of --subset)
#   equivalent: why              (optional: not counted; the reason it cannot be caught)
# An entry whose text is not found exactly once fails the script before anything is built, so
# the list has to follow the code.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
py=/usr/bin/python3
list=$root/scripts/mutations.txt
mode=full
only=()
tests_regex=""
while (($#)); do
  case $1 in
    --subset) mode=subset ;;
    --only) only+=("$2"); mode=only; shift ;;
    --check) mode=check ;;
    --tests) tests_regex=$2; shift ;;
    --list) list=$2; shift ;;
    -h|--help) sed -n '2,30p' "$0"; exit 0 ;;
    *) echo "mutate.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
jobs=${JOBS:-$(nproc)}
timeout_s=${QUADSIM_MUTATE_TIMEOUT:-300}
min_score=${QUADSIM_MUTATE_MIN_SCORE:-90}
hash=$(printf '%s' "$root" | sha1sum | cut -c1-8)
scratch=${QUADSIM_MUTATE_DIR:-/tmp/quadsim-mutate-$(id -u)-$hash}
src=$scratch/src
build=$src/build-mutate

# --- the list: parse and check every entry against the working tree (fails loudly)
# (per process: a --check beside a running mutate.sh of the same checkout must not replace the
# running one's selection)
entries=$scratch/entries.$$.json
mkdir -p "$scratch"
"$py" - "$list" "$root" "$mode" "$entries" "${only[@]+"${only[@]}"}" <<'PY'
import json, sys, os
path, root, mode, out, only = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:]
blocks, cur = [], {}
for n, line in enumerate(open(path, encoding="utf-8"), 1):
    line = line.rstrip("\n")
    if line.startswith("#"):
        continue
    if not line.strip():
        if cur: blocks.append(cur); cur = {}
        continue
    key, sep, val = line.partition(":")
    if not sep or key not in ("id", "file", "find", "replace", "subset", "equivalent"):
        sys.exit(f"{path}:{n}: expected 'key: value' with key id|file|find|replace|subset|equivalent")
    if key in cur:
        sys.exit(f"{path}:{n}: duplicate key '{key}' in entry {cur.get('id', '?')}")
    cur[key] = val[1:] if val.startswith(" ") else val
    cur.setdefault("line", n)
if cur: blocks.append(cur)
bad, ids = [], set()
for b in blocks:
    for k in ("id", "file", "find", "replace"):
        if k not in b:
            bad.append(f"{path}:{b['line']}: entry without '{k}'")
    if "id" not in b or "file" not in b or "find" not in b: continue
    if b["id"] in ids: bad.append(f"{path}:{b['line']}: duplicate id {b['id']}")
    ids.add(b["id"])
    f = os.path.join(root, b["file"])
    if not os.path.isfile(f):
        bad.append(f"{path}:{b['line']}: {b['id']}: file not found: {b['file']}")
        continue
    n = open(f, encoding="utf-8").read().count(b["find"])
    if n != 1:
        bad.append(f"{path}:{b['line']}: {b['id']}: text {'not found' if n == 0 else f'found {n} times'} in {b['file']}: {b['find']!r}")
    if b["find"] == b.get("replace"):
        bad.append(f"{path}:{b['line']}: {b['id']}: replacement equals the text")
for o in only:
    if o not in ids: bad.append(f"--only {o}: no such id in {path}")
if bad:
    print("mutate.sh: the mutation list does not match the code (fix scripts/mutations.txt):", file=sys.stderr)
    for x in bad: print("  " + x, file=sys.stderr)
    sys.exit(1)
sel = [b for b in blocks if (mode == "subset" and b.get("subset", "").strip() == "yes")
       or (mode == "only" and b["id"] in only) or mode in ("full", "check")]
json.dump(sel, open(out, "w"))
eq = sum(1 for b in blocks if "equivalent" in b)
print(f"mutate.sh: {len(blocks)} entries ({eq} marked equivalent) match the code; {len(sel)} selected ({mode})")
PY
[[ $mode == check ]] && { rm -f "$entries"; exit 0; }

# --- scratch copy: only files whose content differs are rewritten (fresh mtime, so make
# rebuilds them); files gone from the tree are removed.
sync_tree() {
  mkdir -p "$src"
  git -C "$root" ls-files -z -co --exclude-standard | "$py" -c '
import os, sys, shutil
root, dst = sys.argv[1], sys.argv[2]
files = [f for f in sys.stdin.buffer.read().decode().split("\0") if f]
keep = set()
for f in files:
    s, d = os.path.join(root, f), os.path.join(dst, f)
    if not os.path.isfile(s) or os.path.islink(s): continue
    keep.add(f)
    data = open(s, "rb").read()
    if os.path.isfile(d) and open(d, "rb").read() == data: continue
    os.makedirs(os.path.dirname(d), exist_ok=True)
    open(d, "wb").write(data)
    shutil.copymode(s, d)
for dp, dn, fn in os.walk(dst):
    rel = os.path.relpath(dp, dst)
    if rel.split(os.sep)[0] in ("build-mutate", ".git"): dn[:] = []; continue
    for n in fn:
        r = os.path.normpath(os.path.join(rel, n))
        if r not in keep: os.remove(os.path.join(dp, n))
' "$root" "$src"
}

planted_file=""
planted_backup=""
revert() {
  if [[ -n $planted_file && -f $planted_backup ]]; then
    cat "$planted_backup" > "$src/$planted_file"  # new mtime: the next build recompiles it
    rm -f "$planted_backup"
  fi
  planted_file=""
}
trap 'revert; rm -f "$entries"' EXIT
trap 'revert; rm -f "$entries"; echo "mutate.sh: interrupted (scratch copy reverted)" >&2; exit 130' INT TERM HUP

export CCACHE_BASEDIR=$src CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

build_tree() {
  nice cmake --build "$build" -j"$jobs" >"$scratch/build.log" 2>&1
}
run_tests() {  # prints the first failed test's name, if any; returns ctest's status
  local rc=0
  local filter=()
  [[ -n $tests_regex ]] && filter=(-R "$tests_regex")
  timeout --signal=KILL "$timeout_s" ctest --test-dir "$build" -j"$jobs" --stop-on-failure \
    --timeout "$timeout_s" "${filter[@]+"${filter[@]}"}" >"$scratch/ctest.log" 2>&1 || rc=$?
  return $rc
}
first_failure() {
  local f=$build/Testing/Temporary/LastTestsFailed.log
  if [[ -s $f ]]; then head -n1 "$f" | cut -d: -f2- | sed "s/  # GetParam().*//"; else echo "(timeout: killed after ${timeout_s} s)"; fi
}

t_start=$SECONDS
sync_tree
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DQUADSIM_BUILD_BENCH=OFF \
  "${launcher[@]}" >"$scratch/configure.log" 2>&1 || { cat "$scratch/configure.log" >&2; exit 1; }
echo "mutate.sh: scratch copy $src; building (log $scratch/build.log)"
build_tree || { tail -n 30 "$scratch/build.log" >&2; echo "mutate.sh: the unmutated tree does not build" >&2; exit 1; }
t0=$SECONDS
rm -f "$build/Testing/Temporary/LastTestsFailed.log"
if ! run_tests; then
  tail -n 30 "$scratch/ctest.log" >&2
  echo "mutate.sh: the unmutated suite fails ($(first_failure)); fix it first" >&2
  exit 1
fi
ntests=$(grep -Eo '[0-9]+ tests passed|tests passed, [0-9]+ tests failed out of [0-9]+' "$scratch/ctest.log" | tail -n1 || true)
echo "mutate.sh: unmutated suite passes ($(grep -Eo 'out of [0-9]+' "$scratch/ctest.log" | tail -n1), $((SECONDS - t0)) s; build $((t0 - t_start)) s)"

n=$("$py" -c 'import json,sys; print(len(json.load(open(sys.argv[1]))))' "$entries")
caught=0 planted=0 equivalent=0
survived=() invalid=() equiv_survived=() equiv_caught=()
for ((i = 0; i < n; i++)); do
  IFS=$'\t' read -r id file equiv < <("$py" -c '
import json,sys; e=json.load(open(sys.argv[1]))[int(sys.argv[2])]
print(e["id"], e["file"], e.get("equivalent", "").replace("\t", " "), sep="\t")' "$entries" "$i")
  t0=$SECONDS
  planted_backup=$scratch/backup
  cp "$src/$file" "$planted_backup"
  planted_file=$file
  "$py" -c '
import json,sys; e=json.load(open(sys.argv[1]))[int(sys.argv[2])]
p=sys.argv[3]; s=open(p,encoding="utf-8").read()
assert s.count(e["find"])==1, "text not found in the scratch copy"
open(p,"w",encoding="utf-8").write(s.replace(e["find"], e["replace"]))' "$entries" "$i" "$src/$file"
  label="[$((i + 1))/$n] $id ($file)"
  if ! build_tree; then
    invalid+=("$id")
    echo "$label: DOES NOT COMPILE (fix the entry; log in $scratch/build.log)"
    grep -m3 -E 'error' "$scratch/build.log" | sed 's/^/    /' || true
    revert
    continue
  fi
  rm -f "$build/Testing/Temporary/LastTestsFailed.log"
  if run_tests; then
    result=survived
  else
    result="caught by $(first_failure)"
  fi
  revert
  if [[ -n $equiv ]]; then
    equivalent=$((equivalent + 1))
    [[ $result == survived ]] && equiv_survived+=("$id") || equiv_caught+=("$id")
    echo "$label: equivalent ($equiv): $result ($((SECONDS - t0)) s)"
    continue
  fi
  planted=$((planted + 1))
  if [[ $result == survived ]]; then
    survived+=("$id")
    echo "$label: SURVIVED ($((SECONDS - t0)) s)"
  else
    caught=$((caught + 1))
    echo "$label: $result ($((SECONDS - t0)) s)"
  fi
done
# rebuild the unmutated tree so the next run starts from it
build_tree || true

echo
echo "mutate.sh: caught $caught/$planted planted mutants ($equivalent marked equivalent, not counted) in $((SECONDS - t_start)) s"
((${#survived[@]})) && echo "  survived: ${survived[*]}"
((${#equiv_caught[@]})) && echo "  marked equivalent but caught (remove the mark): ${equiv_caught[*]}"
((${#invalid[@]})) && echo "  do not compile: ${invalid[*]}"
score=100
((planted > 0)) && score=$((100 * caught / planted))
echo "mutate.sh: score ${score} %"
status=0
((${#invalid[@]})) && status=1
((${#equiv_caught[@]})) && status=1
if [[ $mode == full ]]; then
  ((score < min_score)) && { echo "mutate.sh: score below ${min_score} %" >&2; status=1; }
else
  ((${#survived[@]})) && status=1
fi
exit $status
