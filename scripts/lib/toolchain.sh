# Sourced by scripts/mortar and scripts/test: makes sure the toolchain that
# rust-toolchain.toml pins (channel, wasm32-wasip2 target, rustfmt and clippy) is
# installed, since rustup does not install it by itself where RUSTUP_AUTO_INSTALL=0.

# The channel pinned in rust-toolchain.toml, read from the file so there is one copy.
pinned_channel() {
    sed -n 's/^channel *= *"\(.*\)"/\1/p' "$MORTAR_ROOT/rust-toolchain.toml"
}

ensure_toolchain() {
    local channel
    channel="$(pinned_channel)"
    if ! command -v rustup >/dev/null 2>&1; then
        if command -v cargo >/dev/null 2>&1 && cargo --version | grep -q " ${channel} "; then
            return 0  # a toolchain without rustup, already the pinned one
        fi
        echo "error: rustup is not installed; mortar builds with Rust ${channel} (rust-toolchain.toml)," >&2
        echo "       installed and selected by rustup. Install rustup, then run this again." >&2
        exit 2
    fi
    # `rustup toolchain install` with no name installs what rust-toolchain.toml names
    # (without checking for a newer rustup, which a fresh CARGO_HOME may not hold),
    # its targets and components included; it does nothing when they are there.
    if ! (cd "$MORTAR_ROOT" && rustup toolchain list | grep -q "^${channel}-") \
        || ! (cd "$MORTAR_ROOT" && rustup target list --installed | grep -qx wasm32-wasip2); then
        echo "mortar: installing the pinned Rust toolchain ${channel} with wasm32-wasip2 (once)" >&2
        (cd "$MORTAR_ROOT" && rustup toolchain install --no-self-update) >&2
    fi
}
