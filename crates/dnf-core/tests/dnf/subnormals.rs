//! No subnormal float in a field's working data, whatever state it is driven into (issue 13): a dense random
//! stimulus inhibits most units far below threshold, where the sigmoid once underflowed into subnormals, and a
//! long idle period lets the memory trace decay towards them. Each engine is checked, with its scratch buffers.

use dnf_core::{Border, Engine, FLUSH_BELOW, Field, FieldParams, Grid, KernelSpec, Length};

use crate::common::random;

/// `U(0, 1)^3` per cell, from a fixed seed: the benches' dense stimulus.
fn dense(cells: usize) -> Vec<f32> {
    random(cells, 13, 0.0, 1.0).into_iter().map(|v| v * v * v).collect()
}

/// Steps `field` `dense_steps` times under a dense stimulus, then `idle_steps` times without one, and asserts
/// after every step that no value of `u`, `u_mem`, the output, the lateral input or the scratch is subnormal.
/// Returns how many units ended far below threshold (where the sigmoid is flushed to exactly 0) and whether
/// the memory trace decayed to exactly 0 somewhere during the idle period.
fn drive(mut field: Field, dense_steps: usize, idle_steps: usize) -> (usize, bool) {
    let cells = field.grid().cells();
    let (stimulus, zero) = (dense(cells), vec![0.0_f32; cells]);
    let mut flushed_memory = false;
    for k in 0..dense_steps + idle_steps {
        let s = if k < dense_steps { &stimulus } else { &zero };
        field.step(s, 0.1).unwrap();
        let count = |v: &[f32]| v.iter().filter(|x| x.is_subnormal()).count();
        assert_eq!(
            (count(field.u()), count(field.u_mem()), count(field.output())),
            (0, 0, 0),
            "subnormal values of (u, u_mem, output) after step {k}"
        );
        assert_eq!(field.subnormal_count(), 0, "subnormal values in the working data after step {k}");
        assert!(field.u_mem().iter().all(|&m| m == 0.0 || m.abs() >= FLUSH_BELOW), "u_mem not flushed, step {k}");
        flushed_memory |= k >= dense_steps && field.u_mem().contains(&0.0);
    }
    (field.output().iter().filter(|&&f| f == 0.0).count(), flushed_memory)
}

fn paper_field(grid: Grid, engine: Engine) -> Field {
    let kernel = KernelSpec::paper().build(grid.cell_size_m, 1e-4).unwrap();
    Field::new(grid, FieldParams::paper(), &kernel, Border::Zero, engine).unwrap()
}

#[test]
fn a_dense_stimulus_and_a_long_idle_period_leave_no_subnormal_value_fft() {
    let (inhibited, flushed_memory) = drive(paper_field(Grid::paper(), Engine::Fft), 30, 2000);
    // Without the flush these units' outputs were the subnormal 1 / (1 + e^88.3) = 4.6e-39, and the memory
    // trace decayed towards them.
    assert!(inhibited > 400, "the dense stimulus inhibits most of the 800 units far below threshold: {inhibited}");
    assert!(flushed_memory, "the memory of inhibited units decays to exactly 0 during the idle period");
}

#[test]
fn a_dense_stimulus_and_a_long_idle_period_leave_no_subnormal_value_direct() {
    drive(paper_field(Grid::paper(), Engine::Direct), 30, 200);
}

#[test]
fn a_dense_stimulus_and_a_long_idle_period_leave_no_subnormal_value_separable() {
    // A difference of Gaussians (rank 2) is what the separable engine takes; global inhibition pushes units down.
    let grid = Grid::paper();
    let kernel =
        KernelSpec::Dog { c_exc: 1.5, sigma_exc: Length::Cells(1.0), c_inh: 1.0, sigma_inh: Length::Cells(2.0) }
            .build(grid.cell_size_m, 1e-4)
            .unwrap();
    let params = FieldParams { c_glob: 20.0, ..FieldParams::paper() };
    let field = Field::new(grid, params, &kernel, Border::Periodic, Engine::Separable).unwrap();
    assert_eq!(field.plan().engine(), Engine::Separable);
    drive(field, 30, 2000);
}

#[test]
fn a_dense_stimulus_leaves_no_subnormal_value_on_a_larger_grid() {
    // 200 x 100 at 1 cm with the paper kernel at the same physical width (the benches' 1 cm case): FFT 160 x 256.
    let grid = Grid::new(100, 200, 0.01).unwrap();
    let kernel = KernelSpec::PaperEq2 { sigma: Length::Cells(3.5) }.build(grid.cell_size_m, 1e-4).unwrap();
    let field = Field::new(grid, FieldParams::paper(), &kernel, Border::Zero, Engine::Fft).unwrap();
    drive(field, 20, 40);
}

#[test]
fn set_state_takes_tiny_values_as_zero() {
    let mut field = paper_field(Grid::paper(), Engine::Fft);
    let cells = field.grid().cells();
    let tiny = f32::from_bits(1); // the smallest subnormal
    field.set_state(&vec![tiny; cells], &vec![-1e-30; cells]).unwrap();
    assert!(field.u().iter().chain(field.u_mem()).all(|&v| v == 0.0));
    assert_eq!(field.subnormal_count(), 0);
}
