//! The engines agree on a grid large enough that the FFT engine splits its passes over threads.

use dnf_core::{Border, ConvPlan, Engine, KernelSpec, Length};

#[test]
fn parallel_fft_matches_direct_on_a_1024_square_grid() {
    // A small kernel keeps the direct reference cheap; the FFT's work depends on the grid, not the kernel.
    let kernel = KernelSpec::Gaussian { c: 1.0, sigma: Length::Cells(0.6) }.build(0.01, 1e-4).expect("kernel");
    let (rows, cols) = (1024, 1024);
    let input: Vec<f32> = (0..rows * cols).map(|i| ((i * 7919) % 1000) as f32 / 1000.0).collect();
    let mut outs = Vec::new();
    for engine in [Engine::Direct, Engine::Fft] {
        let plan = ConvPlan::new(rows, cols, &kernel, Border::Zero, engine).expect("plan");
        let mut scratch = plan.scratch();
        let mut out = vec![0.0; rows * cols];
        plan.convolve(&input, &mut out, &mut scratch);
        outs.push(out);
    }
    let scale = outs[0].iter().fold(0.0_f32, |m, v| m.max(v.abs()));
    let err = outs[0].iter().zip(&outs[1]).fold(0.0_f32, |m, (a, b)| m.max((a - b).abs()));
    assert!(err <= 1e-5 * scale.max(1.0), "max |direct - fft| = {err} (scale {scale})");
}
