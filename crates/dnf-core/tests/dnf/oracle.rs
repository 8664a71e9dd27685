//! Every engine agrees with the naive reference to 1e-5 relative: several shapes, kernels, both borders.

use dnf_core::{Border, ConvPlan, Engine, Kernel, KernelSpec, Length, reference};

use crate::common::{random, rel_err};

fn kernels() -> Vec<(&'static str, Kernel)> {
    let named = [
        ("gaussian", KernelSpec::Gaussian { c: 1.0, sigma: Length::Cells(1.5) }),
        (
            "dog",
            KernelSpec::Dog { c_exc: 2.0, sigma_exc: Length::Cells(1.0), c_inh: 1.0, sigma_inh: Length::Metres(0.1) },
        ),
        ("paper_eq2", KernelSpec::paper()),
        ("mexican_hat", KernelSpec::MexicanHat { c: 1.0, sigma: Length::Cells(1.2) }),
    ];
    let mut out: Vec<_> = named.into_iter().map(|(n, s)| (n, s.build(0.05, 1e-4).unwrap())).collect();
    out.push(("explicit_asymmetric", Kernel::explicit(5, 7, random(35, 7, -1.0, 1.0)).unwrap()));
    out.push(("explicit_1x1", Kernel::explicit(1, 1, vec![0.7]).unwrap()));
    out
}

#[test]
fn every_engine_matches_the_reference() {
    let shapes = [(1, 1), (1, 9), (3, 5), (20, 40), (17, 23), (33, 64)];
    let mut checked = 0;
    for (name, kernel) in kernels() {
        for &(rows, cols) in &shapes {
            for border in [Border::Zero, Border::Periodic] {
                let input = random(rows * cols, (rows * 1000 + cols) as u64, -1.0, 1.0);
                let want = reference::convolve(&input, rows, cols, &kernel, border);
                for engine in [Engine::Direct, Engine::Separable, Engine::Fft, Engine::Auto] {
                    let plan = match ConvPlan::new(rows, cols, &kernel, border, engine) {
                        Ok(p) => p,
                        Err(_) if engine == Engine::Separable => continue,
                        Err(e) => panic!("{name} {rows}x{cols} {border:?} {engine:?}: {e}"),
                    };
                    let mut out = vec![f32::NAN; rows * cols];
                    let mut scratch = plan.scratch();
                    // Twice, so stale scratch from a first run cannot hide.
                    plan.convolve(&input, &mut out, &mut scratch);
                    plan.convolve(&input, &mut out, &mut scratch);
                    let abs_sum: f64 = kernel.weights().iter().map(|w| f64::from(w.abs())).sum();
                    let err = rel_err(&out, &want, abs_sum);
                    assert!(
                        err < 1e-5,
                        "{name} {rows}x{cols} {border:?} {engine:?} (as {:?}): rel err {err:e}",
                        plan.engine()
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 150, "only {checked} combinations ran");
}

#[test]
fn gaussian_and_dog_split_exactly_into_rank_one_and_two() {
    let g = KernelSpec::Gaussian { c: 1.0, sigma: Length::Cells(2.0) }.build(0.05, 1e-4).unwrap();
    let dog = KernelSpec::Dog { c_exc: 2.0, sigma_exc: Length::Cells(1.0), c_inh: 1.0, sigma_inh: Length::Cells(3.0) }
        .build(0.05, 1e-4)
        .unwrap();
    let rank = |k: &Kernel| ConvPlan::new(40, 40, k, Border::Zero, Engine::Separable).unwrap().separable_rank();
    assert_eq!(rank(&g), Some(1));
    assert_eq!(rank(&dog), Some(2));
}

#[test]
fn separable_is_refused_for_a_kernel_without_low_rank_split() {
    let k = Kernel::explicit(9, 9, random(81, 3, -1.0, 1.0)).unwrap();
    let err = ConvPlan::new(20, 20, &k, Border::Zero, Engine::Separable).unwrap_err();
    assert!(err.to_string().contains("separable"), "{err}");
}

#[test]
fn auto_picks_fft_for_wide_kernels_on_large_grids_and_not_for_tiny_ones() {
    let wide = KernelSpec::Gaussian { c: 1.0, sigma: Length::Cells(3.0) }.build(0.01, 1e-4).unwrap();
    let paper = KernelSpec::paper().build(0.05, 1e-4).unwrap();
    let big = ConvPlan::new(
        200,
        400,
        &KernelSpec::PaperEq2 { sigma: Length::Metres(0.035) }.build(0.01, 1e-4).unwrap(),
        Border::Zero,
        Engine::Auto,
    )
    .unwrap();
    assert_eq!(big.engine(), Engine::Fft);
    assert_eq!(ConvPlan::new(200, 400, &wide, Border::Zero, Engine::Auto).unwrap().engine(), Engine::Separable);
    assert_ne!(ConvPlan::new(3, 3, &paper, Border::Zero, Engine::Auto).unwrap().engine(), Engine::Fft);
}
