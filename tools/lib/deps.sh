# Installs the Debian packages a stage needs, only those that are missing. Sourced by tools/test and tools/serve.
# Usage: gapfill_deps native|wasm|web|serve|cluster ...
gapfill_deps() {
  local want=()
  for group in "$@"; do
    case "$group" in
      native) want+=(cmake ninja-build g++ pkg-config ccache libceres-dev libeigen3-dev libgtest-dev libbenchmark-dev nlohmann-json3-dev) ;;
      wasm) want+=(emscripten nlohmann-json3-dev) ;;
      web) want+=(chromium) ;;
      serve) want+=(python3) ;;
      cluster) want+=(slurm-wlm munge parallel) ;;  # tests/cli/cluster_*.sh: a private single-node Slurm, GNU parallel
    esac
  done
  local missing=()
  for p in "${want[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    case " $* " in *" wasm "*|*" web "*) missing+=(nodejs npm) ;; esac
  fi
  if [ ${#missing[@]} -gt 0 ]; then
    echo "== installing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# Compiler cache outside the tree (CI starts from a fresh clone; the machine keeps ~/.cache): objects are reused
# across clones because paths are hashed relative to the checkout.
gapfill_ccache() {
  export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/gapfill/ccache}
  export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=true CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-4G}
  GAPFILL_LAUNCHER=""
  if command -v ccache >/dev/null 2>&1; then GAPFILL_LAUNCHER="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
}
