#!/usr/bin/env bash
# The repository is self-contained: no file may point outside it.
#
#   bash scripts/check_refs.sh      exit 0 when clean, 1 with one line per problem
#
# Checks every file git knows (tracked, or new and not ignored), text files only:
#  1. no reference to an external specification or to a folder beside the checkout (the shared
#     folder one level up, its specification file, or its "SPEC" section numbers);
#  2. no absolute path of a particular machine (under work, home, root, Users or mnt at the top
#     of the file system); system paths such as /usr/bin or /tmp in examples are fine;
#  3. every file under docs/ that is mentioned anywhere exists, and every relative link in a
#     Markdown file, [text](path), resolves from that file's folder.
# The patterns below are written with [x] classes so that this file does not match itself.
set -euo pipefail
cd "$(dirname "$0")/.."

status=0
problem() { echo "check_refs: $*"; status=1; }

mapfile -t files < <(git ls-files --cached --others --exclude-standard | sort -u)
text=()
for f in "${files[@]}"; do
  [[ -f $f ]] || continue
  grep -Iq . "$f" 2>/dev/null || continue   # skip binary and empty files
  text+=("$f")
done

# 1 and 2: forbidden strings.
forbidden='\.\./shar[e]d|SPE[C]\.md|SPE[C] §|/wor[k]/|(^|[^[:alnum:]_.~-])/(hom[e]|roo[t]|User[s]|mn[t])/'
while IFS= read -r hit; do
  problem "points outside the repository: $hit"
done < <(grep -nHE "$forbidden" "${text[@]}" || true)

# 3a: mentions of files under docs/.
while IFS=: read -r file line ref; do
  ref=${ref%%[\'\`\"\)\],;:]*}
  ref=${ref%.}
  [[ -e $ref ]] || problem "$file:$line: $ref does not exist"
done < <(grep -noHE '(^|[^[:alnum:]_./-])doc[s]/[[:alnum:]_./-]+' "${text[@]}" \
           | sed -E 's/^([^:]*:[0-9]+:)[^d]*/\1/' || true)

# 3b: relative links in Markdown files.
for f in "${text[@]}"; do
  [[ $f == *.md ]] || continue
  dir=$(dirname "$f")
  while IFS=: read -r line target; do
    target=${target#*](}
    target=${target%)}
    target=${target%% *}
    target=${target%%#*}
    [[ -z $target || $target =~ ^[a-z]+: || $target == /* ]] && continue
    [[ -e $dir/$target ]] || problem "$f:$line: link to $target does not resolve"
  done < <(grep -noE '\]\([^)]+\)' "$f" || true)
done

if (( status == 0 )); then
  echo "check_refs: ${#text[@]} files, no reference outside the repository, every docs/ link resolves"
fi
exit $status
