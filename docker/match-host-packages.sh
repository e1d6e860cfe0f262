#!/usr/bin/env bash
# Run in the image's build stage when docker/image.sh binds the host's ccache: moves the packages
# that ship C/C++ headers (and the other packages built from the same source, which must move
# with them) to the versions the host has, where the Debian mirror still offers them.
# A compiler cache entry is keyed on every header a file includes; the image installs the mirror's
# newest packages, and a host that is behind them (here: glibc 2.36-9+deb12u14 on the host,
# deb12u15 on the mirror, with another pthread_cond_t layout in <pthread.h>) would miss on every
# file. Only the build stage changes: the runtime stage installs the mirror's newest libraries,
# which run what was compiled against the older headers of the same Debian release.
#
#   match-host-packages.sh "pkg=version pkg=version ..."   (the host's dpkg-query list)
# Prints each package it moves and each one it cannot (version no longer on the mirror).
set -euo pipefail
host_list="$1"
[ -n "$host_list" ] || { echo "match-host-packages: empty host package list" >&2; exit 2; }

declare -A host
for pv in $host_list; do host["${pv%%=*}"]="${pv#*=}"; done

# The source packages whose binaries put files under /usr/include.
mapfile -t header_pkgs < <(dpkg-query -S '/usr/include/*' 2>/dev/null | cut -d: -f1 | tr ',' '\n' \
                            | sed 's/^ *//; s/:.*//' | sort -u)
declare -A header_src
while read -r pkg src; do header_src["$src"]=1; done \
  < <(dpkg-query -W -f '${Package} ${source:Package}\n' "${header_pkgs[@]}")

apt-get update -q >/dev/null
pins=()
while read -r pkg src version; do
  [ -n "${header_src[$src]:-}" ] || continue
  want="${host[$pkg]:-}"
  [ -n "$want" ] && [ "$want" != "$version" ] || continue
  if apt-cache madison "$pkg" | awk -F'|' '{ gsub(/ /, "", $2); print $2 }' | grep -qxF "$want"; then
    pins+=("$pkg=$want")
    echo "match-host-packages: $pkg $version -> $want (the host's)"
  else
    echo "match-host-packages: $pkg stays $version (the host's $want is not in the image's apt sources)"
  fi
done < <(dpkg-query -W -f '${Package} ${source:Package} ${Version}\n')

if [ ${#pins[@]} -gt 0 ]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends --allow-downgrades "${pins[@]}" >/dev/null
fi
rm -rf /var/lib/apt/lists/*
echo "match-host-packages: ${#pins[@]} packages moved to the host's versions"
