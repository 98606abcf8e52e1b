#!/usr/bin/env bash
# The service image without a Docker engine or a registry, from Debian packages only:
#   scripts/image.sh [all|build|test]      (default all = build, then test)
#   build  installs podman, buildah and mmdebstrap (scripts/deps.sh image); makes the base image
#          $BASE_IMAGE with `mmdebstrap --variant=minbase bookworm | podman import` once (kept
#          while it exists); builds docker/Dockerfile on it into $IMAGE with buildah (vfs storage,
#          chroot isolation, host network, docker format so HEALTHCHECK survives, layer cache, a
#          ccache directory mounted at /ccache).
#   test   tests/image/test_image.py: the image's server run by `buildah run --isolation=chroot
#          --user <the image's USER>` with a host directory as /data (podman run cannot set
#          rlimits here): POST, poll, plan checked, restart keeps the jobs; then the
#          connection-exhaustion tests of tests/e2e/test_connections.py against it.
# Needs root (buildah's chroot isolation with --user and a volume). Exits 0 when everything
# passed, 77 when the tools cannot be installed or used here (then it prints
# "image stage skipped: <reason>"; scripts/test.sh does not count that as a pass), another
# non-zero code on a failure.
# Environment: JAMPACKER_IMAGE (localhost/jampacker:latest), JAMPACKER_BASE_IMAGE
# (localhost/jampacker-base:bookworm), JAMPACKER_IMAGE_CCACHE (the build's ccache directory,
# ~/.cache/jampacker-image-ccache), JAMPACKER_IMAGE_NOFILE (the server's open-files limit in the
# test container; default the hard limit here), JAMPACKER_IMAGE_LOCK (the lock below,
# /run/lock/jampacker-image.lock), JAMPACKER_IMAGE_LOCK_WAIT_S (how long a second run waits for
# it; default 1800 s, then it gives up with exit 75).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

action=${1:-all}
case "$action" in
  all|build|test) ;;
  *) echo "usage: $0 [all|build|test]" >&2; exit 2 ;;
esac

IMAGE=${JAMPACKER_IMAGE:-localhost/jampacker:latest}
BASE_IMAGE=${JAMPACKER_BASE_IMAGE:-localhost/jampacker-base:bookworm}
# buildah run sets the container's rlimits after it has become the image's user, which cannot
# go above the hard limit it inherits.
hard_nofile=$(ulimit -Hn)
[ "$hard_nofile" != unlimited ] || hard_nofile=65536
NOFILE=${JAMPACKER_IMAGE_NOFILE:-$hard_nofile}
# Every call names the storage driver: overlay needs kernel support these machines lack, and a
# store once made with vfs refuses to be opened with another driver.
podman=(podman --storage-driver=vfs)
buildah=(buildah --storage-driver=vfs)
container_prefix=jampacker-image-test-

skip() { echo "image stage skipped: $*"; exit 77; }
say() { echo "image.sh: $*"; }

# --- tools --------------------------------------------------------------------------------------

[ "$(id -u)" -eq 0 ] ||
  skip "needs root (buildah's chroot isolation with --user and a /data volume; rootless buildah would need subuid ranges)"

# One run at a time per machine: every run shares root's vfs store (the base and image tags,
# the layers prune_layers removes), the image's ccache and the package installs. A second run
# waits for the first; the lock goes with the process (and the build commands it started).
lock=${JAMPACKER_IMAGE_LOCK:-/run/lock/jampacker-image.lock}
lock_wait_s=${JAMPACKER_IMAGE_LOCK_WAIT_S:-1800}
exec {lock_fd}>>"$lock"
if ! flock -n "$lock_fd"; then
  say "waiting up to $lock_wait_s s for the image.sh run that holds $lock (pid $(cat "$lock"))"
  flock -w "$lock_wait_s" "$lock_fd" || {
    say "gave up after $lock_wait_s s: $lock is still held (pid $(cat "$lock"))"
    exit 75
  }
fi
echo $$ >"$lock"  # ours now: the pid a waiting run names
command -v apt-get >/dev/null 2>&1 || skip "no apt-get to install podman, buildah and mmdebstrap"
scripts/deps.sh image || skip "scripts/deps.sh image could not install podman, buildah, mmdebstrap"
"${buildah[@]}" info >/dev/null 2>&1 || skip "buildah cannot open its vfs store: $("${buildah[@]}" info 2>&1 | tail -n 1)"

# --- cleanup on every exit path -----------------------------------------------------------------

container=""
test_group=""
cleanup() {
  # The test runs in its own process group, and so do its servers: in the image, as its user,
  # they no longer die with `buildah run`. Whatever of the group is left goes.
  if [ -n "$test_group" ]; then kill -KILL -- "-$test_group" 2>/dev/null || true; fi
  if [ -n "$container" ]; then "${buildah[@]}" rm "$container" >/dev/null 2>&1 || true; fi
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Test containers left by a run that was killed before its trap ran (their pid is gone).
for name in $("${buildah[@]}" containers --format '{{.ContainerName}}' 2>/dev/null |
              grep "^$container_prefix" || true); do
  kill -0 "${name#"$container_prefix"}" 2>/dev/null || "${buildah[@]}" rm "$name" >/dev/null 2>&1 || true
done

# --- build --------------------------------------------------------------------------------------

make_base() {
  if "${podman[@]}" image exists "$BASE_IMAGE"; then
    say "base $BASE_IMAGE exists (podman rmi it to remake it)"
    return
  fi
  local started=$SECONDS
  # minbase: Essential packages and apt. Merged /usr without the usrmerge package (and its perl);
  # no man pages, docs or locales, as in debian:*-slim (the dpkg options stay in the image, so
  # the Dockerfile's installs leave them out too).
  mmdebstrap --variant=minbase --hook-dir=/usr/share/mmdebstrap/hooks/merged-usr \
    --dpkgopt='path-exclude=/usr/share/man/*' --dpkgopt='path-exclude=/usr/share/info/*' \
    --dpkgopt='path-exclude=/usr/share/locale/*' --dpkgopt='path-exclude=/usr/share/doc/*' \
    --dpkgopt='path-include=/usr/share/doc/*/copyright' \
    bookworm - | "${podman[@]}" import - "$BASE_IMAGE" >/dev/null
  say "base $BASE_IMAGE made in $((SECONDS - started)) s"
}

# The image's own ccache: the base's packages (glibc's headers among them) are newer than a
# host's, so the host's cache would not hit.
ccache_dir() {
  echo "${JAMPACKER_IMAGE_CCACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/jampacker-image-ccache}"
}

# Untagged images without children: earlier builds' layers no tag reaches any more. Removing one
# can leave its parent childless, hence the passes.
prune_layers() {
  local ids
  for _ in 1 2 3 4 5 6 7 8; do
    ids=$("${podman[@]}" images --quiet --filter dangling=true)
    [ -n "$ids" ] || return 0
    # shellcheck disable=SC2086
    "${podman[@]}" rmi $ids >/dev/null 2>&1 || return 0
  done
}

build_image() {
  make_base
  local cache started
  cache=$(ccache_dir)
  mkdir -p "$cache"
  started=$SECONDS
  # --layers: unchanged steps (the package installs) come from the cache; the compile step runs
  # again when a source changes, with ccache. --pull=never: the base exists only here.
  "${buildah[@]}" bud --isolation=chroot --network=host --format docker --layers --force-rm \
    --pull=never --build-arg BASE_IMAGE="$BASE_IMAGE" --volume "$cache:/ccache" \
    -f docker/Dockerfile -t "$IMAGE" .
  # The build stage under its own tag keeps its package layer out of the pruning.
  "${buildah[@]}" bud --isolation=chroot --network=host --format docker --layers --pull=never \
    --build-arg BASE_IMAGE="$BASE_IMAGE" --volume "$cache:/ccache" --target build \
    -f docker/Dockerfile -t "${IMAGE%:*}-build:latest" . >/dev/null
  prune_layers
  local size
  size=$("${podman[@]}" image inspect --format '{{.Size}}' "$IMAGE")
  say "built $IMAGE in $((SECONDS - started)) s, $((size / 1000000)) MB"
}

# --- test ---------------------------------------------------------------------------------------

test_image() {
  "${podman[@]}" image exists "$IMAGE" || { say "no image $IMAGE: run $0 build"; return 1; }
  container=$container_prefix$$
  # The container's rlimits are set here: the connection tests hold thousands of sockets.
  "${buildah[@]}" from --pull=never --name "$container" --ulimit "nofile=$NOFILE:$NOFILE" \
    "$IMAGE" >/dev/null
  # buildah run mounts an anonymous volume of its own over each declared VOLUME, hiding a
  # --volume given for the same path: the test container declares none (the image still does).
  "${buildah[@]}" config --volume /data- "$container"
  # setsid: its own process group, so that cleanup reaches every server it started.
  # Without the lock's descriptor: servers left behind by a killed run must not hold the lock.
  JAMPACKER_IMAGE="$IMAGE" JAMPACKER_IMAGE_CONTAINER="$container" PYTHONDONTWRITEBYTECODE=1 \
    setsid /usr/bin/python3 -m unittest -v tests/image/test_image.py {lock_fd}>&- &
  test_group=$!
  local rc=0
  wait "$test_group" || rc=$?
  return "$rc"
}

case "$action" in
  build) build_image ;;
  test) test_image ;;
  all) build_image; test_image ;;
esac
