//! The dynamics against closed forms and the qualitative behaviour of a field.

use dnf_core::{Border, Engine, Field, FieldParams, Grid, Kernel, KernelSpec, Length};

fn no_interaction() -> Kernel {
    Kernel::explicit(1, 1, vec![0.0]).unwrap()
}

fn params(f: impl FnOnce(&mut FieldParams)) -> FieldParams {
    let mut p = FieldParams::paper();
    f(&mut p);
    p
}

#[test]
fn without_input_u_relaxes_to_h_as_the_closed_form_exponential() {
    let grid = Grid::new(4, 6, 0.05).unwrap();
    let u0 = 0.25_f32; // below threshold: f(u) ~ 4e-6, so the memory term stays negligible
    let run = |substeps: u32| {
        let p = params(|p| {
            p.substeps = substeps;
            p.c_mem = 0.0;
        });
        let mut f = Field::new(grid, p, &no_interaction(), Border::Zero, Engine::Direct).unwrap();
        f.set_state(&[u0; 24], &[0.0; 24]).unwrap();
        let mut worst = 0.0_f64;
        for k in 1..=20 {
            f.step(&[0.0; 24], 0.05).unwrap();
            let t = 0.05 * k as f64;
            let exact = -0.05 + (f64::from(u0) + 0.05) * (-t / 0.2).exp();
            worst = worst.max((f64::from(f.u()[7]) - exact).abs());
        }
        worst
    };
    let (coarse, fine) = (run(1), run(10));
    // Forward Euler's global error is O(dt): about 0.5 * (dt/tau) * amplitude * t/tau * e^(-t/tau) at worst.
    assert!(coarse < 0.02, "Euler error {coarse}");
    assert!(fine < 0.002, "Euler error with 10 substeps {fine}");
    assert!(fine < coarse / 5.0, "substeps must shrink the error: {coarse} -> {fine}");
}

#[test]
fn a_constant_subthreshold_input_settles_at_h_plus_s() {
    let grid = Grid::paper();
    let k = KernelSpec::paper().build(0.05, 1e-4).unwrap();
    let mut f = Field::new(grid, FieldParams::paper(), &k, Border::Zero, Engine::Auto).unwrap();
    let s = vec![0.2_f32; grid.cells()];
    for _ in 0..50 {
        f.step(&s, 0.1).unwrap();
    }
    for &u in f.u() {
        assert!((u - 0.15).abs() < 1e-4, "u = {u}, want h + S = 0.15");
    }
}

#[test]
fn memory_decays_with_tau_mem_after_its_drive_stops() {
    let grid = Grid::new(3, 3, 0.05).unwrap();
    let mut f = Field::new(grid, FieldParams::paper(), &no_interaction(), Border::Zero, Engine::Direct).unwrap();
    // Drive: u held above threshold builds memory towards f(u) = 1.
    let drive = vec![1.5_f32; 9];
    for _ in 0..40 {
        f.step(&drive, 0.1).unwrap();
    }
    let m0 = f64::from(f.u_mem()[4]);
    assert!(m0 > 0.8, "memory built up to {m0}");
    // Drive stops: u far below threshold, so f(u) = 0 and u_mem decays alone.
    f.set_state(&[-2.0; 9], f.u_mem().to_vec().as_slice()).unwrap();
    let quiet = vec![-2.0_f32; 9];
    for k in 1..=20 {
        f.step(&quiet, 0.1).unwrap();
        let exact = m0 * (1.0_f64 - 0.1 / 2.0).powi(k); // Euler of e^(-t / tau_mem)
        let closed = m0 * (-0.1 * k as f64 / 2.0).exp();
        let got = f64::from(f.u_mem()[4]);
        assert!((got - exact).abs() < 1e-5, "step {k}: {got} vs Euler {exact}");
        assert!((got - closed).abs() < 0.02 * m0, "step {k}: {got} vs closed form {closed}");
    }
}

#[test]
fn the_memory_input_gate_releases_unfed_cells_only_and_is_exactly_off_at_0() {
    // One Euler step from u = 0.6, u_mem = 0.8 in every cell, no lateral interaction, stimuli from 0 to 2:
    // u' = u + a (-u + h + s + c_mem m g) with g = clamp(1 - s / mem_gate_stimulus, 0, 1).
    let grid = Grid::new(1, 6, 0.05).unwrap();
    let s = [0.0_f32, 0.25, 0.5, 0.75, 1.0, 2.0];
    let (u0, m0, dt) = (0.6_f32, 0.8_f32, 0.1);
    let step = |gate: f64| {
        let p = params(|p| {
            p.c_mem = -2.0;
            p.mem_gate_stimulus = gate;
        });
        let mut f = Field::new(grid, p, &no_interaction(), Border::Zero, Engine::Direct).unwrap();
        f.set_state(&[u0; 6], &[m0; 6]).unwrap();
        f.step(&s, dt).unwrap();
        f.u().to_vec()
    };
    let a = (dt / 0.2) as f32;
    let expect = |g: f32, s: f32| u0 + a * (-u0 - 0.05 + s + -2.0 * m0 * g);
    // Off: exactly the ungated update, bit for bit, whatever the stimulus.
    let off = step(0.0);
    for (i, &si) in s.iter().enumerate() {
        assert_eq!(off[i].to_bits(), (u0 + a * (-u0 - 0.05 + si + -2.0 * m0) + 0.0).to_bits(), "cell {i}");
    }
    // At 1.0: full inhibition at s = 0, half at s = 0.5, none at and above s = 1.
    let on = step(1.0);
    let gates = [1.0, 0.75, 0.5, 0.25, 0.0, 0.0];
    for (i, (&si, &g)) in s.iter().zip(&gates).enumerate() {
        assert!((on[i] - expect(g, si)).abs() < 1e-6, "cell {i}: u {} want {}", on[i], expect(g, si));
    }
    // A fed cell (s >= the gate) steps as if there were no memory at all; an unfed one as ungated.
    assert!((on[4] - (u0 + a * (-u0 - 0.05 + 1.0))).abs() < 1e-6);
    assert_eq!(on[0].to_bits(), off[0].to_bits());
    assert!(on[3] > off[3] + 0.1, "the gate must lift a fed cell: {} vs {}", on[3], off[3]);
}

fn competition_field(grid: Grid) -> Field {
    // Local excitation, broader inhibition, and global inhibition: a selection field.
    let k = KernelSpec::Dog { c_exc: 1.0, sigma_exc: Length::Metres(0.1), c_inh: 0.5, sigma_inh: Length::Metres(0.2) }
        .build(grid.cell_size_m, 1e-4)
        .unwrap();
    let p = params(|p| {
        p.c_mem = 0.0;
        p.c_glob = 20.0;
    });
    Field::new(grid, p, &k, Border::Zero, Engine::Auto).unwrap()
}

fn blob(grid: &Grid, x_m: f64, y_m: f64, sigma_m: f64, amp: f32, into: &mut [f32]) {
    for r in 0..grid.rows {
        for c in 0..grid.cols {
            let (x, y) = grid.cell_centre_m(r, c);
            let d2 = (x - x_m).powi(2) + (y - y_m).powi(2);
            into[r * grid.cols + c] += amp * (-d2 / (2.0 * sigma_m * sigma_m)).exp() as f32;
        }
    }
}

#[test]
fn a_stronger_stimulus_wins_over_a_weaker_one_under_lateral_inhibition() {
    let grid = Grid::paper();
    let mut f = competition_field(grid);
    let mut s = vec![0.0_f32; grid.cells()];
    blob(&grid, 0.5, 0.5, 0.08, 0.8, &mut s);
    blob(&grid, 1.5, 0.5, 0.08, 0.7, &mut s);
    for _ in 0..60 {
        f.step(&s, 0.1).unwrap();
    }
    let at = |x: f64, y: f64| {
        let (r, c) = grid.cell_at(x, y).unwrap();
        f.u()[r * grid.cols + c]
    };
    let (strong, weak) = (at(0.5, 0.5), at(1.5, 0.5));
    eprintln!("strong {strong} weak {weak}");
    assert!(strong > 0.5, "the stronger stimulus forms a peak: u = {strong}");
    assert!(weak < 0.5, "the weaker one is suppressed below threshold: u = {weak}");
    // Without interaction both would sit near h + S: the inhibition is what pulled the weak one down.
    assert!(weak < -0.05 + 0.7 - 0.1, "weak site inhibited below h + S: u = {weak}");
    let peak = f.peak();
    assert!((peak.x_m - 0.5).abs() <= 0.05 && (peak.y_m - 0.5).abs() <= 0.05);
}

#[test]
fn grid_refinement_keeps_the_peak_in_place_and_its_height_within_5_percent() {
    let run = |cell: f64| {
        let grid = Grid::covering(2.0, 1.0, cell).unwrap();
        let mut f = competition_field(grid);
        let mut s = vec![0.0_f32; grid.cells()];
        blob(&grid, 1.2, 0.4, 0.15, 0.8, &mut s);
        blob(&grid, 0.6, 0.7, 0.15, 0.5, &mut s);
        for _ in 0..100 {
            f.step(&s, 0.05).unwrap();
        }
        f.peak()
    };
    let (coarse, fine) = (run(0.05), run(0.025));
    assert!((coarse.x_m - fine.x_m).abs() <= 0.05 && (coarse.y_m - fine.y_m).abs() <= 0.05, "{coarse:?} vs {fine:?}");
    assert!((coarse.x_m - 1.2).abs() <= 0.05 && (coarse.y_m - 0.4).abs() <= 0.05, "{coarse:?}");
    let rel = ((coarse.u - fine.u) / fine.u).abs();
    eprintln!("coarse {coarse:?} fine {fine:?}");
    assert!(coarse.u > 0.5 && rel < 0.05, "peak heights {} vs {} differ by {rel}", coarse.u, fine.u);
}

#[test]
fn noise_is_reproducible_from_its_seed() {
    let grid = Grid::new(10, 10, 0.05).unwrap();
    let k = KernelSpec::Gaussian { c: 0.5, sigma: Length::Cells(1.0) }.build(0.05, 1e-4).unwrap();
    let run = |seed: u64| {
        let p = params(|p| {
            p.noise_q = 0.05;
            p.noise_seed = seed;
        });
        let mut f = Field::new(grid, p, &k, Border::Periodic, Engine::Auto).unwrap();
        for _ in 0..10 {
            f.step(&vec![0.1; 100], 0.1).unwrap();
        }
        let first = f.u().to_vec();
        f.reset();
        for _ in 0..10 {
            f.step(&vec![0.1; 100], 0.1).unwrap();
        }
        assert_eq!(first, f.u(), "reset restarts the same noise sequence");
        first
    };
    assert_eq!(run(1), run(1));
    assert_ne!(run(1), run(2));
    let spread = run(3).iter().fold((f32::MAX, f32::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    assert!(spread.1 - spread.0 > 1e-3, "noise moved the field: {spread:?}");
}
