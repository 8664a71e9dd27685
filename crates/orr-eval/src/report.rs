//! The Markdown tables and the CSV files.

use std::fmt::Write as _;

use orr_sim::conditions;

use crate::{Estimate, Evaluation, PAPER_TABLE_II, Rate, Variant, condition_label};

fn pct(r: &Rate) -> String {
    format!("{:.1} [{:.1}, {:.1}]", 100.0 * r.p, 100.0 * r.lo, 100.0 * r.hi)
}

fn est(e: Option<Estimate>, digits: usize) -> String {
    match e {
        Some(e) => format!("{:.d$} [{:.d$}, {:.d$}]", e.value, e.lo, e.hi, d = digits),
        None => "-".into(),
    }
}

/// Table II side by side: one row per condition, the paper's groups A and B, then each method's success rate at the
/// end of the hold with its 95 % Wilson interval, in percent.
pub fn success_table(eval: &Evaluation) -> String {
    let mut s = String::from("| condition | paper A | paper B |");
    for m in &eval.methods {
        let _ = write!(s, " {m} |");
    }
    s.push_str("\n|---|---|---|");
    s.push_str(&"---|".repeat(eval.methods.len()));
    s.push('\n');
    for (c, cond) in conditions().iter().enumerate() {
        let (a, b) = PAPER_TABLE_II[c];
        let _ = write!(s, "| {} | {a:.2} | {b:.2} |", condition_label(cond));
        for m in 0..eval.methods.len() {
            let cell = eval.cell(m, c).map(|x| pct(&x.success)).unwrap_or_default();
            let _ = write!(s, " {cell} |");
        }
        s.push('\n');
    }
    s
}

/// Every metric: one row per condition and method.
pub fn detail_table(eval: &Evaluation) -> String {
    let mut s = String::from(
        "| condition | method | success % | first recognised correct % | recognised at all % | \
         time to recognition median s | p90 s | wrong switches / trial |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (c, cond) in conditions().iter().enumerate() {
        for m in 0..eval.methods.len() {
            let Some(cell) = eval.cell(m, c) else { continue };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                condition_label(cond),
                cell.method,
                pct(&cell.success),
                pct(&cell.first_correct),
                pct(&cell.recognised),
                est(cell.ttr_median, 2),
                est(cell.ttr_p90, 2),
                est(cell.wrong_switches_mean, 2),
            );
        }
    }
    s
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| format!("{v:.6}")).unwrap_or_default()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_owned() }
}

/// `summary.csv`: one row per method and condition, every metric with its interval.
pub fn summary_csv(eval: &Evaluation) -> String {
    let mut s = String::from(
        "method,condition,trials,success,success_lo,success_hi,first_correct,first_correct_lo,first_correct_hi,\
         recognised,recognised_lo,recognised_hi,ttr_median_s,ttr_median_lo,ttr_median_hi,ttr_p90_s,ttr_p90_lo,\
         ttr_p90_hi,wrong_switches_mean,wrong_switches_lo,wrong_switches_hi,paper_a,paper_b\n",
    );
    for cell in &eval.cells {
        let e = |x: Option<Estimate>| [opt(x.map(|e| e.value)), opt(x.map(|e| e.lo)), opt(x.map(|e| e.hi))].join(",");
        let r = |r: &Rate| format!("{:.6},{:.6},{:.6}", r.p, r.lo, r.hi);
        let (a, b) = PAPER_TABLE_II[cell.condition_index % 4];
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{:.2},{:.2}",
            csv_field(&cell.method),
            csv_field(&condition_label(&cell.condition)),
            cell.success.n,
            r(&cell.success),
            r(&cell.first_correct),
            r(&cell.recognised),
            e(cell.ttr_median),
            e(cell.ttr_p90),
            e(cell.wrong_switches_mean),
            a / 100.0,
            b / 100.0,
        );
    }
    s
}

/// `ttr.csv`: the distribution of the times to recognition, one row per method, condition and distinct time with
/// how many recognised references took it. Times fall on the 0.1 s ticks, so this is every time, losslessly, in a
/// file a hundred times smaller than one row per reference; `trials` is the number of references of the condition
/// (the counts sum to the recognised ones).
pub fn ttr_csv(eval: &Evaluation) -> String {
    let mut s = String::from("method,condition,trials,ttr_s,count\n");
    for cell in &eval.cells {
        // Milliseconds: the times are whole ticks, so rounding to 1 ms merges only equal times.
        let mut ms: Vec<i64> = cell.ttr_secs.iter().map(|t| (t * 1e3).round() as i64).collect();
        ms.sort_unstable();
        for group in ms.chunk_by(|a, b| a == b) {
            let _ = writeln!(
                s,
                "{},{},{},{:.3},{}",
                csv_field(&cell.method),
                csv_field(&condition_label(&cell.condition)),
                cell.success.n,
                group[0] as f64 * 1e-3,
                group.len()
            );
        }
    }
    s
}

/// The sweep as a Markdown table: one row per variant, success per condition, the mean, the median time to
/// recognition over the conditions' pooled recognised references, and the mean wrong switches.
pub fn sweep_table(variants: &[Variant]) -> String {
    let mut s = String::from("| parameter | value | method |");
    for c in conditions() {
        let _ = write!(s, " {} |", condition_label(&c));
    }
    s.push_str(" mean success | median TTR s | wrong switches |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for v in variants {
        let _ = write!(s, "| {} | {} | {} |", v.group, v.label, v.method);
        for c in &v.cells {
            let _ = write!(s, " {:.1} |", 100.0 * c.success.p);
        }
        let (ttr, wrong) = pooled(v);
        let _ = writeln!(
            s,
            " {:.1} | {} | {} |",
            100.0 * v.mean_success(),
            ttr.map(|t| format!("{t:.2}")).unwrap_or_else(|| "-".into()),
            wrong.map(|w| format!("{w:.2}")).unwrap_or_else(|| "-".into())
        );
    }
    s
}

fn pooled(v: &Variant) -> (Option<f64>, Option<f64>) {
    let ttr: Vec<f64> = v.cells.iter().flat_map(|c| c.ttr_secs.iter().copied()).collect();
    let wrong: Vec<f64> = v.cells.iter().flat_map(|c| c.wrong_switches.iter().copied()).collect();
    (crate::metrics::quantile(&ttr, 0.5), crate::metrics::mean(&wrong))
}

/// `sweep.csv`: one row per variant and condition.
pub fn sweep_csv(variants: &[Variant]) -> String {
    let mut s = String::from(
        "parameter,value,method,noise_scale,condition,trials,success,success_lo,success_hi,first_correct,\
         ttr_median_s,wrong_switches_mean\n",
    );
    for v in variants {
        for c in &v.cells {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{},{}",
                v.group,
                csv_field(&v.label),
                csv_field(&v.method),
                v.noise_scale,
                csv_field(&condition_label(&c.condition)),
                c.success.n,
                c.success.p,
                c.success.lo,
                c.success.hi,
                c.first_correct.p,
                opt(c.ttr_median.map(|e| e.value)),
                opt(c.wrong_switches_mean.map(|e| e.value)),
            );
        }
    }
    s
}
