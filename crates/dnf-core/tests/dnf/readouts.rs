//! Readouts: softmax, argmax, peak position, margin.

use dnf_core::{Grid, argmax, fast_exp, local_maxima, margin, peak, softmax};

#[test]
fn softmax_is_stable_for_huge_values_and_sums_to_one() {
    let v = [1000.0_f32, 999.0, -1000.0, 0.0];
    let mut out = [0.0; 4];
    softmax(&v, 1.0, &mut out);
    assert!(out.iter().all(|p| p.is_finite() && *p >= 0.0));
    assert!((out.iter().sum::<f32>() - 1.0).abs() < 1e-6);
    let e = (-1.0_f32).exp();
    assert!((out[0] - 1.0 / (1.0 + e)).abs() < 1e-6);
    assert_eq!(argmax(&out).0, 0);
    // Lower temperature sharpens.
    let mut sharp = [0.0; 4];
    softmax(&v, 0.1, &mut sharp);
    assert!(sharp[0] > out[0]);
}

#[test]
fn fast_exp_is_accurate_across_the_range() {
    let mut worst = 0.0_f64;
    for i in -8000..=8000 {
        let x = i as f32 / 100.0;
        let want = f64::from(x).exp();
        let got = f64::from(fast_exp(x));
        worst = worst.max(((got - want) / want).abs());
    }
    assert!(worst < 1e-6, "worst relative error {worst:e}");
    assert!(fast_exp(-1e6) >= 0.0 && fast_exp(1e6).is_finite());
}

#[test]
fn peak_reports_the_cell_centre_in_metres() {
    let g = Grid::paper();
    let mut v = vec![0.0_f32; g.cells()];
    v[7 * 40 + 12] = 2.0;
    let p = peak(&g, &v);
    assert_eq!((p.row, p.col, p.index), (7, 12, 7 * 40 + 12));
    assert!((p.x_m - 0.625).abs() < 1e-12 && (p.y_m - 0.375).abs() < 1e-12);
    assert_eq!(g.cell_at(p.x_m, p.y_m), Some((7, 12)));
    assert_eq!(g.cell_at(2.0, 0.5), None);
}

#[test]
fn margin_compares_separate_peaks_not_neighbours() {
    let g = Grid::new(5, 9, 0.05).unwrap();
    let mut v = vec![0.0_f32; g.cells()];
    v[2 * 9 + 2] = 1.0;
    v[2 * 9 + 3] = 0.9; // shoulder of the same peak, not a second peak
    v[2 * 9 + 7] = 0.6;
    let m = local_maxima(&g, &v);
    assert_eq!(m[0], (2 * 9 + 2, 1.0));
    assert_eq!(m[1], (2 * 9 + 7, 0.6));
    assert!((margin(&g, &v).unwrap() - 0.4).abs() < 1e-6);
    let single = {
        let mut s = vec![0.0_f32; g.cells()];
        for (i, x) in s.iter_mut().enumerate() {
            *x = -(((i / 9) as f32 - 2.0).powi(2) + ((i % 9) as f32 - 4.0).powi(2));
        }
        s
    };
    assert_eq!(margin(&g, &single), None);
}
