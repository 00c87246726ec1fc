#!/usr/bin/env bash
# The tree listing of docs/architecture.md (its ```tree block) against the
# repository's folders: every folder listed exists and every folder of the
# repository (build folders, .git and dot-folders other than .ci aside) is
# listed.   check_tree_listing.sh [ROOT]
set -euo pipefail
root="$(cd "${1:-$(dirname "${BASH_SOURCE[0]}")/../..}" && pwd)"
doc="$root/docs/architecture.md"
listed=$(awk '/^```tree$/{on=1; next} /^```$/{on=0} on{print $1}' "$doc" | sed 's#/$##' | sort)
[[ -n "$listed" ]] || { echo "tree listing: no \`\`\`tree block in $doc"; exit 1; }
actual=$(cd "$root" && find . -mindepth 1 -type d \( -name build -o -name '.git' -o -name 'build-*' \) -prune -o -type d -print |
  sed 's#^\./##' | grep -Ev '^\.[^c]|^\.c[^i]' | sort)
missing=$(comm -13 <(echo "$listed") <(echo "$actual"))
stale=$(comm -23 <(echo "$listed") <(echo "$actual"))
status=0
[[ -z "$missing" ]] || { echo "tree listing: folders not in docs/architecture.md:"; sed 's/^/  /' <<<"$missing"; status=1; }
[[ -z "$stale" ]] || { echo "tree listing: listed folders that do not exist:"; sed 's/^/  /' <<<"$stale"; status=1; }
[[ $status -eq 0 ]] && echo "tree listing: $(wc -l <<<"$listed") folders, docs/architecture.md matches the repository"
exit $status
