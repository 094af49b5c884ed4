# Sourced by scripts/test and .ci/run: the programs that the tests run and nobody on this
# project wrote, and the Debian packages that bring them. Missing ones are installed with
# apt-get (through sudo when the user is not root), saying so first.
#   bubblewrap, util-linux  the jail of Rust builds (bwrap, setsid, prlimit)
#   chromium                the replay and chart checks
#   nodejs, npm             Khronos's glTF validator, the MCP Inspector, the viewer's build
#   python3-venv            the exporters' and the MCP SDK's checkers (tests/python)

missing_system_packages() {
    local missing=""
    command -v bwrap >/dev/null 2>&1 || missing="$missing bubblewrap"
    { command -v setsid && command -v prlimit; } >/dev/null 2>&1 || missing="$missing util-linux"
    command -v "${CHROMIUM:-chromium}" >/dev/null 2>&1 || missing="$missing chromium"
    command -v node >/dev/null 2>&1 || missing="$missing nodejs"
    command -v npm >/dev/null 2>&1 || missing="$missing npm"
    python3 -c "import venv, ensurepip" >/dev/null 2>&1 || missing="$missing python3 python3-venv"
    echo "$missing"
}

ensure_system_packages() {
    local missing sudo=""
    missing="$(missing_system_packages)"
    [ -n "$missing" ] || return 0
    if ! command -v apt-get >/dev/null 2>&1; then
        echo "error: the tests need these programs, Debian's packages:$missing" >&2
        echo "       (no apt-get here: install their equivalents, then run this again)" >&2
        exit 2
    fi
    if [ "$(id -u)" -ne 0 ]; then
        if ! command -v sudo >/dev/null 2>&1; then
            echo "error: the tests need Debian's packages:$missing; as root run: apt-get install$missing" >&2
            exit 2
        fi
        sudo="sudo"
    fi
    echo "mortar: installing the tests' system packages:$missing (${sudo:+sudo }apt-get install)" >&2
    # shellcheck disable=SC2086  # the list is words
    $sudo apt-get update -qq && $sudo apt-get install -y -qq --no-install-recommends $missing
}
