#!/usr/bin/env bash
# Build cost of the derive: a crate deriving every catalogue robot against the same
# crate without the derives, its dependencies already built, release profile; median
# of 5 rebuilds each. Also the instruction count of the forklift's generated `inverse`
# beside the hand-written closed forms (39)-(43), from the disassembly.
# Usage: bash benches/build_cost.sh   (from the repository root)
set -euo pipefail
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP:-}" ] && trap - EXIT
mkdir -p "$work/src"
ln -s "$root/robots" "$work/robots"
cat > "$work/Cargo.toml" <<TOML
[package]
name = "derive_cost"
version = "0.0.0"
edition = "2024"
[dependencies]
wmr = { path = "$root", default-features = false }
[features]
derives = []
[workspace]
[profile.release]
codegen-units = 1
TOML
{
  echo '#![no_std]'
  echo '#[allow(unused_imports)]'
  echo 'use wmr::{Posture, Robot, Velocity};'
  i=0
  for f in "$root"/robots/*.yaml; do
    n=$(basename "$f" .yaml)
    echo "#[cfg(feature = \"derives\")] #[derive(wmr::WmrController)] #[wmr(path = \"robots/$n.yaml\")] pub struct R$i;"
    i=$((i+1))
  done
  cat <<'RS'
#[cfg(feature = "derives")]
#[derive(wmr::WmrController)]
#[wmr(path = "robots/forklift.yaml")]
pub struct Forklift;

/// The generated inverse, kept out of line so that its code can be counted.
#[cfg(feature = "derives")]
#[unsafe(no_mangle)]
#[inline(never)]
pub fn derived_inverse(p: &Posture, v: &Velocity, out: &mut [f64; 5]) -> bool {
    match Forklift::inverse(p, v, &ForkliftSensed::default()) {
        Ok(s) => {
            *out = [s.velocity.omega, s.command.left.phi_dot, s.command.right.phi_dot, s.command.steer.beta, s.command.steer.phi_dot];
            true
        }
        Err(_) => false,
    }
}

/// The paper's closed forms (39)-(43), by hand.
#[unsafe(no_mangle)]
#[inline(never)]
pub fn hand_inverse(p: &Posture, v: &Velocity, out: &mut [f64; 5]) -> bool {
    use wmr::Float;
    let (s, c) = Float::sin_cos(p.theta);
    let fwd = v.vx * c + v.vy * s;
    let lat = -v.vx * s + v.vy * c;
    let a = (2.70 - 1.45) / 1.45 * fwd;
    let phi3 = -Float::sqrt(a * a + lat * lat) / 0.19;
    *out = [-fwd / 1.45, -(lat - 0.46 / 1.45 * fwd) / 0.229, -(lat + 0.46 / 1.45 * fwd) / 0.229, Float::atan(a / lat), if lat < 0.0 { -phi3 } else { phi3 }];
    out.iter().all(|x| x.is_finite())
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
RS
} > "$work/src/lib.rs"
printf '[lib]\ncrate-type = ["rlib"]\n[profile.dev]\npanic = "abort"\n' >> "$work/Cargo.toml"
sed -i 's/^\[profile.release\]$/[profile.release]\npanic = "abort"/' "$work/Cargo.toml"
cd "$work"
cargo build --release --features derives -q 2>/dev/null || cargo build --release --features derives
cargo build --release -q
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
time_build() {
  for _ in 1 2 3 4 5; do
    touch src/lib.rs
    s=$(date +%s.%N); cargo build --release -q "$@"; e=$(date +%s.%N)
    echo "$e - $s" | bc
  done | median
}
with=$(time_build --features derives)
without=$(time_build)
robots=$(ls "$root"/robots/*.yaml | wc -l)
echo "crate build with $((robots + 1)) derives: ${with} s; without: ${without} s; the derive adds $(echo "$with - $without" | bc) s"
cargo build --release -q --features derives
lib=$(ls target/release/libderive_cost.rlib)
objdump -d --no-show-raw-insn "$lib" > dis.txt 2>/dev/null || true
count() { awk -v f="<$1>:" '$0 ~ f {on=1; next} on && /^$/ {exit} on && /\t/ {n++} END {print n+0}' dis.txt; }
echo "instructions: derived_inverse $(count derived_inverse), hand_inverse $(count hand_inverse) (calls into libm sin_cos, atan and sqrt not counted)"
