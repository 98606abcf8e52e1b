#!/usr/bin/env bash
# The one list of Debian packages Jampacker needs. README, CI and docker/Dockerfile all call this
# script, so the lists cannot drift. Installs only what is missing.
#   scripts/deps.sh build     compiler, CMake, Boost (Beast/Asio), nlohmann-json, SQLite,
#                             GoogleTest, OpenSSL (SHA-256), CLI11 (argument parsing), COIN-OR
#                             CLP (equilibrium LPs), Bullet (physics simulation), libxml2
#                             (VMAC order.xml / packlist.xml), Eigen, CGAL (irregular items:
#                             hulls, mesh inside tests and mesh IO; the binary links GMP), the
#                             executor's FCL, OMPL, OpenCV (imgproc) and KDL (tests), libpq (the
#                             PostgreSQL stores), OpenCV imgcodecs (plan pictures: PNG encoding)
#   scripts/deps.sh test      build + Python (jsonschema, yaml) for e2e, Node/npm for the OpenAPI
#                             lint, wrk + nginx for bench/http_bench.sh, curl, clang-format (the
#                             style check, scripts/format.sh), PostgreSQL (server and psql, for
#                             scripts/pg.sh: the PostgreSQL store tests), clang + libFuzzer
#                             (scripts/fuzz.sh), chromium (tests/web: the viewer in a real browser)
#   scripts/deps.sh runtime   what the release binary links against (readelf -d: NEEDED; OpenCV's
#                             imgcodecs for the PNG pictures, with GDAL behind it: about +190 MB
#                             of image, docs/deployment.md), plus curl for HEALTHCHECK and CA
#                             certificates (https callbacks)
#   scripts/deps.sh image     podman, buildah, mmdebstrap (scripts/image.sh builds and runs the
#                             image without a Docker engine) + the e2e harness's Python
set -euo pipefail

build=(cmake g++ make ccache pkg-config libboost1.74-dev nlohmann-json3-dev libsqlite3-dev
       libgtest-dev libssl-dev libcli11-dev coinor-libclp-dev libbullet-dev libxml2-dev
       libeigen3-dev libcgal-dev libfcl-dev libompl-dev libopencv-imgproc-dev liborocos-kdl-dev
       libpq-dev libopencv-imgcodecs-dev)
# Debian 12's nodejs is 18.20 and npm 9.2: tests/openapi pins linters whose engines admit them.
test_extra=(python3 python3-jsonschema python3-yaml nodejs npm wrk nginx curl clang-format
            postgresql clang libfuzzer-14-dev chromium)
runtime=(libsqlite3-0 libssl3 libstdc++6 coinor-libclp1 libbullet3.24 libxml2 libgmp10 curl
         libfcl0.7 libompl16 libopencv-core406 libopencv-imgproc406 libpq5 ca-certificates
         libopencv-imgcodecs406)
image=(podman buildah mmdebstrap python3 python3-jsonschema python3-yaml)

case "${1:-}" in
  build) wanted=("${build[@]}") ;;
  test) wanted=("${build[@]}" "${test_extra[@]}") ;;
  runtime) wanted=("${runtime[@]}") ;;
  image) wanted=("${image[@]}") ;;
  *) echo "usage: $0 build|test|runtime|image" >&2; exit 2 ;;
esac

# A package counts as present when dpkg has it installed. npm also counts when an `npm` command
# exists: NodeSource's nodejs bundles npm and conflicts with Debian's separate npm package.
missing=()
for pkg in "${wanted[@]}"; do
  if dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'ok installed'; then continue; fi
  if [ "$pkg" = npm ] && command -v npm >/dev/null 2>&1; then continue; fi
  missing+=("$pkg")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps.sh $1: all ${#wanted[@]} packages present"
  exit 0
fi

echo "deps.sh $1: installing ${missing[*]}"
sudo=()
if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
