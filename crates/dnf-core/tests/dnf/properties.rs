//! Property tests: kernel symmetry, translation equivariance of every engine, bounded activation.

use dnf_core::{Border, ConvPlan, Engine, Field, FieldParams, Grid, Kernel, KernelSpec, Length};
use proptest::prelude::*;

fn named_kernel() -> impl Strategy<Value = KernelSpec> {
    let len = prop_oneof![(0.3..4.0_f64).prop_map(Length::Cells), (0.01..0.2_f64).prop_map(Length::Metres)];
    prop_oneof![
        len.clone().prop_map(|sigma| KernelSpec::PaperEq2 { sigma }),
        (0.1..5.0_f64, len.clone()).prop_map(|(c, sigma)| KernelSpec::MexicanHat { c, sigma }),
        (0.1..5.0_f64, len.clone()).prop_map(|(c, sigma)| KernelSpec::Gaussian { c, sigma }),
        (0.1..5.0_f64, len.clone(), 0.0..3.0_f64, len)
            .prop_map(|(c_exc, sigma_exc, c_inh, sigma_inh)| KernelSpec::Dog { c_exc, sigma_exc, c_inh, sigma_inh }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn named_kernels_are_symmetric_odd_and_centred(spec in named_kernel()) {
        let k = spec.build(0.05, 1e-4).unwrap();
        prop_assert!(k.rows() % 2 == 1 && k.cols() == k.rows());
        let r = k.radius_rows() as isize;
        for dr in -r..=r {
            for dc in -r..=r {
                let w = k.at(dr, dc);
                prop_assert_eq!(w, k.at(-dr, -dc));
                prop_assert_eq!(w, k.at(dc, dr));
                prop_assert_eq!(w, k.at(-dr, dc));
            }
        }
    }

    #[test]
    fn convolution_commutes_with_translation_away_from_borders(
        seed in 0_u64..1000,
        shift_r in -3_isize..=3,
        shift_c in -3_isize..=3,
        engine in prop_oneof![Just(Engine::Direct), Just(Engine::Fft), Just(Engine::Auto)],
        periodic in any::<bool>(),
    ) {
        let (rows, cols) = (24, 30);
        let k = Kernel::explicit(5, 5, crate::common::random(25, seed, -1.0, 1.0)).unwrap();
        let border = if periodic { Border::Periodic } else { Border::Zero };
        let plan = ConvPlan::new(rows, cols, &k, border, engine).unwrap();
        // A compact pattern in the middle, and the same pattern shifted.
        let pattern = crate::common::random(36, seed + 1, -1.0, 1.0);
        let place = |dr: isize, dc: isize| {
            let mut v = vec![0.0_f32; rows * cols];
            for i in 0..6 {
                for j in 0..6 {
                    let (r, c) = ((9 + i as isize + dr) as usize, (12 + j as isize + dc) as usize);
                    v[r * cols + c] = pattern[i * 6 + j];
                }
            }
            v
        };
        let mut scratch = plan.scratch();
        let (mut a, mut b) = (vec![0.0; rows * cols], vec![0.0; rows * cols]);
        plan.convolve(&place(0, 0), &mut a, &mut scratch);
        plan.convolve(&place(shift_r, shift_c), &mut b, &mut scratch);
        for r in 0..rows as isize {
            for c in 0..cols as isize {
                let (sr, sc) = (r + shift_r, c + shift_c);
                if sr < 0 || sc < 0 || sr >= rows as isize || sc >= cols as isize {
                    continue;
                }
                let (x, y) = (a[(r * cols as isize + c) as usize], b[(sr * cols as isize + sc) as usize]);
                prop_assert!((x - y).abs() < 1e-4, "({r},{c}): {x} vs {y}");
            }
        }
    }

    #[test]
    fn activation_stays_within_its_a_priori_bound(
        seed in 0_u64..1000,
        amp in 0.0_f32..3.0,
        spec in named_kernel(),
    ) {
        // With dt / tau <= 1 each Euler step is a convex mix of u and a drive bounded by
        // |h| + |S| + sum |w| + |c_mem| (since 0 <= f, u_mem <= 1), so |u| never exceeds that bound.
        let grid = Grid::new(12, 16, 0.05).unwrap();
        let k = spec.build(0.05, 1e-4).unwrap();
        let p = FieldParams::paper();
        let mut f = Field::new(grid, p, &k, Border::Zero, Engine::Auto).unwrap();
        let s = crate::common::random(grid.cells(), seed, -amp, amp + 1e-6);
        let wsum: f64 = f.plan().kernel().weights().iter().map(|w| f64::from(w.abs())).sum();
        let bound = (p.h.abs() + f64::from(amp) + wsum + p.c_mem.abs()) as f32 * 1.0001 + 1e-6;
        for _ in 0..30 {
            f.step(&s, 0.1).unwrap();
            prop_assert!(f.u().iter().all(|u| u.abs() <= bound), "bound {bound}");
            prop_assert!(f.u_mem().iter().all(|m| (0.0..=1.0).contains(m)));
            prop_assert!(f.output().iter().all(|o| (0.0..=1.0).contains(o)));
        }
    }
}
