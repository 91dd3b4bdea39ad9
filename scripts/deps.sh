# Debian 12 packages catchsim builds and tests with; sourced by setup.sh and test.sh.
CATCHSIM_PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev libnlopt-dev nlohmann-json3-dev libcli11-dev
  libbullet-dev libassimp-dev liburdfdom-dev libconsole-bridge-dev libzstd-dev
  libpng-dev libegl-dev libgl-dev libgl1-mesa-dri libcairo2-dev fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)

# What CI adds to run every test rather than skip some: a single-node Slurm for the job-array
# test, Chromium for the report test, clang with its sanitizer and libFuzzer runtimes for the
# asan preset (which also builds the fuzz targets), matplotlib and pandas for the Python examples,
# jsonschema to check the scenario schema with JSON Schema's own validator, pip to install the
# pinned gymnasium (tests/gymnasium/requirements.txt) that the environments' test runs, and venv
# for the `pip install .` into a fresh environment (tests/pip_install_test.sh). The @mcap/core conformance test uses the machine's own
# Node.js and npm (these machines ship them; Debian's npm package would replace that Node.js).
CATCHSIM_CI_PACKAGES=(
  slurmctld slurmd slurm-client chromium clang libclang-rt-14-dev
  python3-matplotlib python3-pandas python3-jsonschema python3-pip python3-venv
)

# Installs whatever is missing; does nothing (and needs no network) when all are present.
catchsim_install_deps() {
  catchsim_install_packages "${CATCHSIM_PACKAGES[@]}"
}

catchsim_install_packages() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [[ ${#missing[@]} -eq 0 ]] && return 0
  echo "catchsim: installing ${missing[*]}" >&2
  local sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

catchsim_build() {
  cmake --preset release >/dev/null
  cmake --build --preset release -j"$(nproc)"
}
