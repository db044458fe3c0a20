#!/usr/bin/env bash
# Builds the browser viewer as a static site into OUT_DIR (index.html, the JS glue, the .wasm):
#   bash web/build.sh OUT_DIR
# With rustup it uses the wasm32-unknown-unknown target (`rustup target add wasm32-unknown-unknown`);
# without that target it uses Debian's Rust for the web (`apt-get install rustc-web cargo-web rust-web-src
# lld-16`), building the standard library from source. wasm-bindgen-cli, at exactly the wasm-bindgen version
# in Cargo.lock, comes from PATH or is installed once into target/web-tools.
set -euo pipefail

usage() { echo "usage: bash web/build.sh OUT_DIR" >&2; exit 2; }
[ $# -eq 1 ] || usage
out=$1
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
target=wasm32-unknown-unknown
profile=web
wasm_dir="$root/target/web/$target/$profile"

command -v brotli >/dev/null 2>&1 || { echo "error: brotli not found: the page is written with a Brotli copy beside each file (apt-get install brotli)" >&2; exit 1; }

bindgen_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
[ -n "$bindgen_version" ] || { echo "error: no wasm-bindgen in Cargo.lock" >&2; exit 1; }

# The compiler: rustup's with the wasm target, else Debian's web toolchain.
if command -v rustup >/dev/null 2>&1 && rustup target list --installed 2>/dev/null | grep -qx "$target"; then
    echo "building with rustup's $target target" >&2
    build=(cargo rustc)
    build_std=()
elif [ -x /usr/bin/cargo ] && [ -x /usr/bin/rustc ] && [ -d /usr/lib/rustlib/src/rust/library ] \
    && command -v wasm-ld-16 >/dev/null 2>&1; then
    echo "building with Debian's web toolchain ($(/usr/bin/rustc --version)), std from source" >&2
    export RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1
    export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER=wasm-ld-16
    build=(/usr/bin/cargo rustc)
    # std built from source with its `optimize_for_size` choices (smaller sorting and formatting code): the
    # .wasm 2 % smaller gzipped (docs/PERFORMANCE.md). rustup's prebuilt std has no such switch.
    build_std=(-Zbuild-std=std,panic_abort -Zbuild-std-features=optimize_for_size)
else
    cat >&2 <<MSG
error: no Rust toolchain for $target. Either
  rustup target add $target
or (Debian, where rustup cannot download the target)
  apt-get install -y rustc-web cargo-web rust-web-src lld-16
MSG
    exit 1
fi

# wasm-bindgen-cli at the lock's version: the JS glue must match the crate exactly.
bindgen=""
if command -v wasm-bindgen >/dev/null 2>&1 && [ "$(wasm-bindgen --version)" = "wasm-bindgen $bindgen_version" ]; then
    bindgen=$(command -v wasm-bindgen)
else
    tools="$root/target/web-tools"
    bindgen="$tools/bin/wasm-bindgen"
    if ! [ -x "$bindgen" ] || [ "$("$bindgen" --version)" != "wasm-bindgen $bindgen_version" ]; then
        echo "installing wasm-bindgen-cli $bindgen_version into $tools (once, 2 to 4 minutes on 2 cores)" >&2
        # A debug build without debug info: half the build of an optimised one and the same output; it then
        # runs for seconds instead of one (docs/TESTING.md).
        CARGO_PROFILE_DEV_DEBUG=false \
            cargo install --quiet --debug wasm-bindgen-cli --version "$bindgen_version" --root "$tools" --bin wasm-bindgen
    fi
fi

# WebAssembly SIMD (every browser since 2023: Chrome 91, Firefox 89, Safari 16.4): egui's glyph rasteriser
# (vello_cpu, through fearless_simd) then compiles its 128-bit path only, instead of a scalar fallback that is
# several times larger.
export RUSTFLAGS="${RUSTFLAGS:-} -C target-feature=+simd128"

# Everything is written beside OUT_DIR first and moved into place whole: a failed build leaves OUT_DIR as it was.
mkdir -p "$(dirname "$out")"
staging=$(mktemp -d "$(dirname "$out")/.web-build.XXXXXX")
trap 'rm -rf "$staging"' EXIT
# The viewer, built with FEATURES (none or `--features webgl`) and given its JS glue in DIR. Without the name
# section (function names for a debugger's stack traces): a fifth of the file.
build_viewer() {
    local dir=$1
    shift
    CARGO_TARGET_DIR="$root/target/web" "${build[@]}" --lib --crate-type cdylib --target "$target" \
        --profile "$profile" --locked "${build_std[@]}" "$@"
    "$bindgen" --target web --no-typescript --remove-name-section --remove-producers-section \
        --out-dir "$dir" "$wasm_dir/mecanum_mrac.wasm"
}
# Two builds: the whole viewer (WebGPU and WebGL2) at the site's root, and in webgpu/ the same viewer without
# WebGL2 (no GL backend, no naga), a third smaller, which index.html loads where the browser offers WebGPU.
build_viewer "$staging" --features webgl
build_viewer "$staging/webgpu"
cp web/index.html web/style.css "$staging/"
# Pre-compressed copies beside the files, for servers that send them (Caddy `precompressed br gzip`, nginx
# `gzip_static on` and ngx_brotli's `brotli_static on`): Brotli at quality 11 makes the .wasm a fifth smaller
# than gzip -9. gzip's -n keeps the bytes the same from build to build (brotli stores no name or time).
for file in "$staging"/mecanum_mrac_bg.wasm "$staging"/mecanum_mrac.js "$staging"/webgpu/mecanum_mrac_bg.wasm \
    "$staging"/webgpu/mecanum_mrac.js "$staging"/index.html "$staging"/style.css; do
    gzip -9 -n -k "$file"
    brotli -q 11 -k "$file"
done
rm -rf "$out"
mv "$staging" "$out"
trap - EXIT
chmod 755 "$out"
sizes() { echo "$(stat -c %s "$1") bytes, $(stat -c %s "$1.gz") gzipped, $(stat -c %s "$1.br") with Brotli"; }
echo "wrote $out (mecanum_mrac_bg.wasm: $(sizes "$out/mecanum_mrac_bg.wasm"); webgpu/: $(sizes "$out/webgpu/mecanum_mrac_bg.wasm"))"
