//! `Field::set_params`: new dynamics for a running field, its state kept.

use dnf_core::{Border, DnfError, Engine, Field, FieldParams, Grid, KernelSpec};

fn field(params: FieldParams) -> Field {
    let grid = Grid::new(12, 16, 0.05).unwrap();
    let kernel = KernelSpec::paper().build(0.05, 1e-4).unwrap();
    Field::new(grid, params, &kernel, Border::Zero, Engine::Direct).unwrap()
}

fn bump(n: usize) -> Vec<f32> {
    (0..n).map(|i| if (60..70).contains(&i) { 0.9 } else { 0.0 }).collect()
}

#[test]
fn retuned_field_steps_as_a_field_built_with_the_new_parameters_from_the_same_state() {
    let mut running = field(FieldParams::paper());
    let stimulus = bump(12 * 16);
    for _ in 0..5 {
        running.step(&stimulus, 0.1).unwrap();
    }
    let mut new = FieldParams::paper();
    new.h = -0.2;
    new.tau_secs = 0.3;
    new.beta = 30.0;
    let mut fresh = field(new);
    fresh.set_state(running.u(), running.u_mem()).unwrap();
    let before = running.u().to_vec();
    running.set_params(new).unwrap();
    assert_eq!(running.u(), before.as_slice(), "the state is kept");
    assert_eq!(running.output(), fresh.output(), "f(u) follows the new beta");
    for _ in 0..5 {
        running.step(&stimulus, 0.1).unwrap();
        fresh.step(&stimulus, 0.1).unwrap();
    }
    assert_eq!(running.u(), fresh.u());
    assert_eq!(running.u_mem(), fresh.u_mem());
    assert_eq!(running.params(), &new);
}

#[test]
fn bad_parameters_are_refused_and_change_nothing() {
    let mut f = field(FieldParams::paper());
    let mut bad = FieldParams::paper();
    bad.tau_secs = -1.0;
    let err = f.set_params(bad).unwrap_err();
    assert!(matches!(err, DnfError::InvalidParameter { name: "tau_secs", .. }), "{err:?}");
    assert_eq!(f.params(), &FieldParams::paper());
}
