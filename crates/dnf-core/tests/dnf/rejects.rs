//! Bad parameters and bad stimuli are errors that name the value and the rule; the state is untouched.

use dnf_core::{Border, DnfError, Engine, Field, FieldParams, Grid, Kernel, KernelSpec, Length};

fn field() -> Field {
    let grid = Grid::paper();
    let k = KernelSpec::paper().build(grid.cell_size_m, 1e-4).unwrap();
    Field::new(grid, FieldParams::paper(), &k, Border::Zero, Engine::Auto).unwrap()
}

#[test]
fn bad_parameters_name_the_parameter_the_rule_and_the_value() {
    type Case = (fn(&mut FieldParams), &'static str);
    let cases: [Case; 8] = [
        (|p| p.tau_secs = -1.0, "tau_secs must be finite and > 0 s, got -1"),
        (|p| p.tau_mem_secs = 0.0, "tau_mem_secs must be finite and > 0 s, got 0"),
        (|p| p.beta = f64::NAN, "beta must be finite and > 0, got NaN"),
        (|p| p.h = f64::INFINITY, "h must be finite, got inf"),
        (
            |p| p.mem_gate_stimulus = -0.1,
            "mem_gate_stimulus must be finite and >= 0 (stimulus units; 0 = off), got -0.1",
        ),
        (|p| p.c_glob = -0.5, "c_glob must be finite and >= 0, got -0.5"),
        (|p| p.noise_q = -1.0, "noise_q must be finite and >= 0, got -1"),
        (|p| p.substeps = 0, "substeps must be >= 1, got 0"),
    ];
    let k = Kernel::explicit(1, 1, vec![0.0]).unwrap();
    for (mutate, message) in cases {
        let mut p = FieldParams::paper();
        mutate(&mut p);
        let err = Field::new(Grid::paper(), p, &k, Border::Zero, Engine::Auto).unwrap_err();
        assert_eq!(err.to_string(), message);
    }
}

#[test]
fn bad_grids_and_kernels_are_refused() {
    assert_eq!(Grid::new(0, 4, 0.05), Err(DnfError::EmptyGrid { rows: 0, cols: 4 }));
    assert!(Grid::new(2, 2, -0.05).unwrap_err().to_string().contains("cell_size_m"));
    let err = Grid::covering(2.0, 1.0, 0.03).unwrap_err();
    assert_eq!(err.to_string(), "width_m = 2 m is not a whole number of 0.03 m cells");
    assert_eq!(Grid::covering(2.0, 1.0, 0.05).unwrap(), Grid::paper());
    assert!(matches!(Kernel::explicit(2, 3, vec![0.0; 6]), Err(DnfError::KernelShape { rows: 2, cols: 3, len: 6 })));
    assert!(matches!(Kernel::explicit(3, 3, vec![0.0; 8]), Err(DnfError::KernelShape { .. })));
    let err = Kernel::explicit(1, 3, vec![0.0, f32::NAN, 0.0]).unwrap_err();
    assert_eq!(err.to_string(), "kernel value at row 0, col 1 is not finite: NaN");
    let err = KernelSpec::Gaussian { c: 1.0, sigma: Length::Metres(-0.1) }.build(0.05, 1e-4).unwrap_err();
    assert_eq!(err.to_string(), "sigma must be finite and > 0, got -0.1");
    let err = KernelSpec::Gaussian { c: 1.0, sigma: Length::Metres(10.0) }.build(0.01, 1e-4).unwrap_err();
    assert!(matches!(err, DnfError::KernelTooLarge { .. }), "{err}");
}

#[test]
fn a_bad_stimulus_is_an_error_and_leaves_the_state_intact() {
    let mut f = field();
    let mut s = vec![0.3_f32; 800];
    f.step(&s, 0.1).unwrap();
    let before = (f.u().to_vec(), f.u_mem().to_vec());
    let err = f.step(&s[..799], 0.1).unwrap_err();
    assert_eq!(err.to_string(), "stimulus has 799 values, the field has 800 (20 rows x 40 cols)");
    s[41] = f32::NAN;
    let err = f.step(&s, 0.1).unwrap_err();
    assert_eq!(err.to_string(), "stimulus value at row 1, col 1 is not finite: NaN");
    s[41] = 0.0;
    assert!(f.step(&s, -0.1).unwrap_err().to_string().starts_with("dt_secs must be"));
    assert!(f.step(&s, f64::NAN).is_err());
    assert_eq!((f.u().to_vec(), f.u_mem().to_vec()), before);
    assert!(f.u().iter().all(|v| v.is_finite()));
}
