//! The forklift's inverse kinematics as generated C (`wmr generate --lang c`, compiled
//! with `cc -O2`) beside the derived Rust and the hand-written closed forms (39)-(43),
//! on the same 1024 varying inputs as `benches/kinematics.rs`, in one run.
//!
//! The header is printed here by `wmr_codegen::c::header` and compiled at start-up into
//! a shared object with a loop over the inputs (one `forklift_inverse` per input, each
//! result kept as black_box keeps the Rust ones), loaded with `dlopen`: the loop is
//! gcc's, so one foreign call serves 1024 controller calls, as the Rust loops are
//! rustc's. The C answers are checked
//! against the derived ones (1e-12) before anything is timed. Without a C compiler
//! (`CC`, default `cc`) the C benchmark says so and is skipped; `CFLAGS` adds flags.
//! Run: `cargo bench --bench c_forklift`.

use common::{Forklift, forklift_by_hand, inputs};
use divan::{Bencher, black_box};
use std::ffi::{CString, c_void};
use std::path::PathBuf;
use wmr::{Posture, Robot, Velocity};

mod common;

fn main() {
    divan::main();
}

const N: usize = 1024;

/// The derived answer in the order of the floor and the C `flat`: omega, phi_dot of
/// left and right, beta and phi_dot of steer.
fn derived(p: &Posture, v: &Velocity) -> [f64; 5] {
    let s = Forklift::inverse(p, v, &Default::default()).expect("admissible inputs");
    let c = &s.command;
    [s.velocity.omega, c.left.phi_dot, c.right.phi_dot, c.steer.beta, c.steer.phi_dot]
}

/// The posture and velocity as the header declares them.
#[repr(C)]
struct CPosture {
    x: f64,
    y: f64,
    theta: f64,
}

#[repr(C)]
struct CVelocity {
    vx: f64,
    vy: f64,
    omega: f64,
    has_omega: bool,
}

/// The C side: the batch loop and an accessor, around the generated header.
const DRIVER: &str = r#"#include "forklift.h"
#include <stddef.h>

/* The timed loop: one forklift_inverse per input, into out[i] with keep_all (for the
 * check against the derived Rust), else all into out[0], which the compiler must assume
 * read after each call (what divan's black_box does to the Rust results). Its only
 * caller, so that gcc inlines the controller as rustc inlines the derived one. */
int forklift_batch(const forklift_posture *p, const forklift_velocity *v, int n,
                   forklift_solution *out, int keep_all)
{
    const forklift_sensed sensed = forklift_sensed_initial();
    int failed = 0;
    int i;
    for (i = 0; i < n; ++i) {
        forklift_solution *o = keep_all ? &out[i] : out;
        failed += forklift_inverse(&p[i], &v[i], &sensed, o) != FORKLIFT_OK;
        __asm__ __volatile__("" : : "r"(o) : "memory");
    }
    return failed;
}

size_t forklift_solution_size(void)
{
    return sizeof(forklift_solution);
}

/* Solution i as omega, left, right phi_dot, steer beta, phi_dot. */
void forklift_flat(const forklift_solution *out, int i, double *x)
{
    x[0] = out[i].velocity.omega;
    x[1] = out[i].command.left.phi_dot;
    x[2] = out[i].command.right.phi_dot;
    x[3] = out[i].command.steer.beta;
    x[4] = out[i].command.steer.phi_dot;
}
"#;

type Batch = unsafe extern "C" fn(*const CPosture, *const CVelocity, i32, *mut c_void, i32) -> i32;
type Size = unsafe extern "C" fn() -> usize;
type Flat = unsafe extern "C" fn(*const c_void, i32, *mut f64);

/// The compiled C controller, loaded.
struct CForklift {
    batch: Batch,
    size: usize,
    flat: Flat,
}

/// Prints the header, compiles it with the driver (`cc -std=c99 -O2`) and loads it;
/// `None` (with the reason on stderr) without a working C compiler.
fn compile_c() -> Option<CForklift> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let model = wmr::model::Model::load(root.join("robots/forklift.yaml")).expect("forklift");
    let options = wmr_codegen::c::Options {
        float: wmr_codegen::FloatType::F64,
        prefix: "forklift".into(),
        source: "robots/forklift.yaml".into(),
    };
    let header = wmr_codegen::c::header(&model, &options).expect("the header");
    let dir = std::env::temp_dir().join(format!("wmr-bench-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).ok()?;
    std::fs::write(dir.join("forklift.h"), header).ok()?;
    std::fs::write(dir.join("driver.c"), DRIVER).ok()?;
    let so = dir.join("libforklift.so");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let extra = std::env::var("CFLAGS").unwrap_or_default();
    let status = std::process::Command::new(&cc)
        .args(["-std=c99", "-O2", "-fPIC", "-shared"])
        .args(extra.split_whitespace())
        .arg("-o")
        .arg(&so)
        .arg(dir.join("driver.c"))
        .arg("-lm")
        .status();
    if !status.is_ok_and(|s| s.success()) {
        eprintln!("c_forklift: `{cc}` did not compile the generated header; skipped");
        return None;
    }
    let path = CString::new(so.to_string_lossy().as_bytes()).ok()?;
    // SAFETY: a shared object just built from the generated header and the driver above,
    // whose three functions have exactly the signatures `Batch`, `Size` and `Flat`.
    unsafe {
        let lib = libc::dlopen(path.as_ptr(), libc::RTLD_NOW);
        if lib.is_null() {
            eprintln!("c_forklift: cannot load {}; skipped", so.display());
            return None;
        }
        let sym = |name: &str| {
            let n = CString::new(name).unwrap();
            libc::dlsym(lib, n.as_ptr())
        };
        let b = sym("forklift_batch");
        let (s, f) = (sym("forklift_solution_size"), sym("forklift_flat"));
        if b.is_null() || s.is_null() || f.is_null() {
            return None;
        }
        let size: Size = std::mem::transmute::<*mut c_void, Size>(s);
        Some(CForklift {
            batch: std::mem::transmute::<*mut c_void, Batch>(b),
            size: size(),
            flat: std::mem::transmute::<*mut c_void, Flat>(f),
        })
    }
}

mod inverse {
    use super::*;

    #[divan::bench]
    fn derived_rust(b: Bencher) {
        let xs = inputs::<Forklift>(N);
        let sensed = Default::default();
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                let _ = black_box(Forklift::inverse(black_box(p), v, &sensed));
            }
        });
    }

    #[divan::bench]
    fn hand_written(b: Bencher) {
        let xs = inputs::<Forklift>(N);
        for (p, v) in &xs {
            let (hand, d) = (forklift_by_hand(p, v).unwrap(), derived(p, v));
            assert!(hand.iter().zip(&d).all(|(a, b)| (a - b).abs() < 1e-9), "{hand:?} {d:?}");
        }
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                black_box(forklift_by_hand(black_box(p), v));
            }
        });
    }

    #[divan::bench]
    fn c_gcc_o2(b: Bencher) {
        let Some(c) = compile_c() else { return };
        let xs = inputs::<Forklift>(N);
        let ps: Vec<CPosture> =
            xs.iter().map(|(p, _)| CPosture { x: p.x, y: p.y, theta: p.theta }).collect();
        let vs: Vec<CVelocity> = xs
            .iter()
            .map(|(_, v)| CVelocity { vx: v.vx, vy: v.vy, omega: 0.0, has_omega: false })
            .collect();
        // u64 words: aligned for the doubles of forklift_solution.
        let mut out = vec![0u64; N * c.size.div_ceil(8)];
        // SAFETY: N inputs of the header's layouts, and room for N solutions.
        let failed =
            unsafe { (c.batch)(ps.as_ptr(), vs.as_ptr(), N as i32, out.as_mut_ptr().cast(), 1) };
        assert_eq!(failed, 0, "every input admissible");
        for (i, (p, v)) in xs.iter().enumerate() {
            let mut x = [0.0; 5];
            // SAFETY: solution i was written by the batch above.
            unsafe { (c.flat)(out.as_ptr().cast(), i as i32, x.as_mut_ptr()) };
            let d = derived(p, v);
            assert!(
                x.iter().zip(&d).all(|(a, b)| (a - b).abs() <= 1e-12 * (1.0 + b.abs())),
                "{x:?} {d:?}"
            );
        }
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            // SAFETY: N inputs of the header's layouts.
            let slot = black_box(out.as_mut_ptr().cast());
            black_box(unsafe { (c.batch)(black_box(ps.as_ptr()), vs.as_ptr(), N as i32, slot, 0) })
        });
    }
}
