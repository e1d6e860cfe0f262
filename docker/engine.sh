# Sourced by docker/image.sh and docker/deploy-test.sh: which container engine to use
# and, for podman, the one-time setup this machine kind needs (docs/deployment.md).
# Sets USAR_ENGINE_CMD (an array: the engine and its global flags) once an engine is chosen.

USAR_ENGINE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usar_as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null 2>&1; then sudo "$@"
  else echo "need root (or sudo) to run: $*" >&2; return 1; fi
}

# docker when a Docker engine answers (a client alone does not count), else podman.
usar_engine_detect() {
  if command -v docker >/dev/null 2>&1 && timeout 10 docker info >/dev/null 2>&1; then
    echo docker
  else
    echo podman
  fi
}

# Run the chosen engine: usar_engine ARGS...
usar_engine() { "${USAR_ENGINE_CMD[@]}" "$@"; }

usar_engine_select() {
  case "$1" in
    docker) USAR_ENGINE_CMD=(docker) ;;
    # crun fails on this kind ("cgroups in hybrid mode not supported"): runc, explicitly.
    podman) USAR_ENGINE_CMD=(podman --runtime /usr/sbin/runc) ;;
    *) echo "unknown container engine '$1' (allowed: docker, podman)" >&2; return 2 ;;
  esac
}

# Sets KEY in [SECTION] of /etc/containers/containers.conf (or $USAR_CONTAINERS_CONF) unless set already.
# $1 SECTION, $2 KEY, $3 the line to add, $4 a comment saying why, $5 the progress function.
usar_containers_conf_ensure() {
  local section="$1" key="$2" line="$3" why="$4" say="$5" conf="${USAR_CONTAINERS_CONF:-/etc/containers/containers.conf}"
  if [ -f "$conf" ] && grep -q "^[[:space:]]*$key[[:space:]]*=" "$conf"; then
    "$say" "$conf: $key set already ($(grep -m1 "^[[:space:]]*$key[[:space:]]*=" "$conf" | tr -d ' '))"
  elif [ -f "$conf" ] && grep -q "^\[$section\]" "$conf"; then
    usar_as_root sed -i "/^\[$section\]/a # $why\n$line" "$conf"
    "$say" "$conf: added $line under [$section]"
  else
    printf '\n[%s]\n# %s\n%s\n' "$section" "$why" "$line" | usar_as_root tee -a "$conf" >/dev/null
    "$say" "$conf: wrote [$section] $line"
  fi
}

# The packages (role "image"), containers.conf. $1: a function that prints a progress line.
usar_podman_setup() {
  local say="$1" missing="" p
  for p in $("$USAR_ENGINE_ROOT/usar" packages image); do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
  done
  if [ -n "$missing" ]; then
    "$say" "installing Debian packages:$missing"
    usar_as_root env DEBIAN_FRONTEND=noninteractive apt-get update -q
    # shellcheck disable=SC2086
    usar_as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing
  else
    "$say" "packages $("$USAR_ENGINE_ROOT/usar" packages image): installed"
  fi
  usar_containers_conf_ensure containers default_ulimits "default_ulimits = []" \
    "the sandbox forbids raising RLIMIT_NOFILE (setrlimit: Operation not permitted)" "$say"
  usar_containers_conf_ensure engine runtime 'runtime = "runc"' \
    'crun: "cgroups in hybrid mode not supported"; restarts (podman container cleanup) use this too' "$say"
}

# The host's Debian mirror (first URIs of /etc/apt/sources.list.d/debian.sources, else sources.list).
usar_debian_mirror() {
  local m=""
  [ -f /etc/apt/sources.list.d/debian.sources ] \
    && m="$(awk '$1 == "URIs:" { print $2; exit }' /etc/apt/sources.list.d/debian.sources)"
  [ -n "$m" ] || m="$(awk '$1 == "deb" && $0 !~ /security/ { print $2; exit }' /etc/apt/sources.list 2>/dev/null)"
  echo "${m:-http://deb.debian.org/debian}"
}

# A base image from debootstrap --variant=minbase bookworm, imported and tagged NAME
# (every Debian base the Dockerfile names is this one image). $1: NAME, $2: progress function.
usar_podman_make_base() {
  local name="$1" say="$2" dir mirror id
  local local_base=localhost/usar-debian-bookworm-minbase:latest
  if ! podman image exists "$local_base"; then
    mirror="$(usar_debian_mirror)"
    dir="$(mktemp -d /var/tmp/usar-debootstrap.XXXXXX)"
    "$say" "debootstrap --variant=minbase bookworm from $mirror (into $dir)"
    usar_as_root debootstrap --variant=minbase bookworm "$dir" "$mirror" >"$dir.log" 2>&1 \
      || { tail -20 "$dir.log" >&2; return 1; }
    # the host's apt sources (bookworm, -updates, -security): the image gets the host's package versions
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      usar_as_root cp /etc/apt/sources.list.d/debian.sources "$dir/etc/apt/sources.list.d/debian.sources"
      usar_as_root rm -f "$dir/etc/apt/sources.list"
    fi
    usar_as_root rm -rf "$dir/var/cache/apt/archives/"*.deb "$dir/var/lib/apt/lists/"*
    id="$(usar_as_root tar -C "$dir" -c . | podman import - "$local_base")"
    usar_as_root rm -rf "$dir" "$dir.log"
    "$say" "imported $local_base (${id:0:19})"
  fi
  podman tag "$local_base" "docker.io/library/$name"
  "$say" "base image $name: tagged from $local_base"
}
