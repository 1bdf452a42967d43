#!/usr/bin/env bash
# Installs every Debian 12 package that phongcl's build, tests and benchmarks need.
# Idempotent: packages already present are left alone, and nothing is asked when all are.
set -euo pipefail

packages=(
    build-essential cmake pkg-config             # toolchain
    pocl-opencl-icd ocl-icd-opencl-dev            # the OpenCL CPU device and the ICD loader
    opencl-headers opencl-clhpp-headers clinfo    # C and C++ (CL/opencl.hpp) headers
    libglm-dev                                    # host math
    libopenimageio-dev openimageio-tools          # image I/O; idiff/oiiotool for comparisons
    nlohmann-json3-dev                            # scene files
    catch2                                        # tests (2.13)
    clang                                         # fuzz targets (libFuzzer): scripts/run-fuzzers.sh
    python3-matplotlib                            # benchmark charts
    python3-openimageio python3-numpy             # the README's G-buffer example in Python (tested)
    libopenmpi-dev openmpi-bin                    # MPI: frames and sequences across ranks (docs/distributed.md)
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
    echo "install-deps: all ${#packages[@]} packages present"
    exit 0
fi

sudo=""
if ((EUID != 0)); then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
