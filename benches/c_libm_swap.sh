#!/usr/bin/env bash
# Where the generated C's time goes: the forklift's `forklift_inverse` from
# `wmr generate --lang c`, compiled with cc -O2, timed in one C program on the inputs of
# benches/c_forklift.rs, linked once with the C library's sin/cos/atan and once with the
# libm crate's (the Rust runtime's), exported from a small static library. Prints both
# (best of 500 batches of 1024 calls, ns per call) and their ratio.
# Usage: bash benches/c_libm_swap.sh   (from the repository root, after a release build)
set -euo pipefail
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
libm=$(grep -A1 '^name = "libm"' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
"$root/target/release/wmr" generate robots/forklift.yaml --lang c --out "$work" >/dev/null
mkdir -p "$work/shim/src"
cat > "$work/shim/Cargo.toml" <<TOML
[package]
name = "shim"
version = "0.0.0"
edition = "2021"
[lib]
crate-type = ["staticlib"]
[dependencies]
libm = "=$libm"
[profile.release]
panic = "abort"
[workspace]
TOML
cat > "$work/shim/src/lib.rs" <<'RS'
#![no_std]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! { loop {} }
#[unsafe(no_mangle)]
pub extern "C" fn rust_eh_personality() {}
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sincos(x: f64, s: *mut f64, c: *mut f64) {
    let (a, b) = libm::sincos(x);
    unsafe { *s = a; *c = b; }
}
#[unsafe(no_mangle)]
pub extern "C" fn sin(x: f64) -> f64 { libm::sin(x) }
#[unsafe(no_mangle)]
pub extern "C" fn cos(x: f64) -> f64 { libm::cos(x) }
#[unsafe(no_mangle)]
pub extern "C" fn atan(x: f64) -> f64 { libm::atan(x) }
RS
(cd "$work/shim" && cargo build --release --offline --quiet)
cat > "$work/time.c" <<'C'
#define _POSIX_C_SOURCE 199309L
#include "forklift.h"
#include <stdio.h>
#include <time.h>
#define N 1024
static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}
int main(void)
{
    static forklift_posture p[N];
    static forklift_velocity v[N];
    static forklift_solution out[N];
    const forklift_sensed s = forklift_sensed_initial();
    double best = 1e9;
    int i, k;
    for (i = 0; i < N; ++i) {
        double t = i * 0.37;
        p[i].x = sin(t); p[i].y = cos(t); p[i].theta = 0.3 * t;
        v[i].vx = 0.5 * cos(t); v[i].vy = 0.5 + 0.2 * sin(t); v[i].omega = 0; v[i].has_omega = false;
    }
    for (k = 0; k < 500; ++k) {
        double t0 = now(), t1;
        for (i = 0; i < N; ++i) {
            if (forklift_inverse(&p[i], &v[i], &s, &out[i]) != FORKLIFT_OK) return 1;
        }
        t1 = now();
        if (t1 - t0 < best) best = t1 - t0;
    }
    printf("%.2f\n", best / N * 1e9);
    return 0;
}
C
cc -std=c99 -O2 -I"$work" -o "$work/glibc" "$work/time.c" -lm
cc -std=c99 -O2 -I"$work" -o "$work/crate" "$work/time.c" "$work/shim/target/release/libshim.a" -lm
nm "$work/crate" | grep -q ' T sincos$'
g=$("$work/glibc"); c=$("$work/crate")
awk -v g="$g" -v c="$c" 'BEGIN { printf "C library math: %s ns; libm crate math: %s ns; ratio %.2f\n", g, c, c / g }'
