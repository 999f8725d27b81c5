//! Small statistics helpers.

/// Arithmetic mean; NaN for no values.
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// The `q`-quantile (0..=1) by linear interpolation between order statistics; NaN for no values.
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (s.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    s[lo] + (s[hi] - s[lo]) * (pos - lo as f64)
}

/// A least-squares line `y = a + b x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    /// `a`.
    pub intercept: f64,
    /// `b`.
    pub slope: f64,
    /// Standard error of the slope from the residuals (`sqrt(SSE / (n - 2) / Sxx)`).
    pub slope_se: f64,
    /// Points fitted.
    pub n: usize,
}

/// Fits a line by least squares; `None` for fewer than 3 points or all x equal.
pub fn fit_line(x: &[f64], y: &[f64]) -> Option<LineFit> {
    let n = x.len().min(y.len());
    if n < 3 {
        return None;
    }
    let (mx, my) = (mean(&x[..n]), mean(&y[..n]));
    let sxx: f64 = x[..n].iter().map(|a| (a - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = x[..n]
        .iter()
        .zip(&y[..n])
        .map(|(a, b)| (a - mx) * (b - my))
        .sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let sse: f64 = x[..n]
        .iter()
        .zip(&y[..n])
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    Some(LineFit {
        intercept,
        slope,
        slope_se: (sse / (n - 2) as f64 / sxx).sqrt(),
        n,
    })
}

/// Counts of `v` in `bins` equal bins over `[lo, hi]` (values outside go to the end bins).
pub fn histogram(v: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<usize> {
    let mut c = vec![0; bins.max(1)];
    let width = (hi - lo) / c.len() as f64;
    for &x in v.iter().filter(|x| x.is_finite()) {
        let k = if width > 0.0 {
            ((x - lo) / width).floor()
        } else {
            0.0
        };
        let k = (k.max(0.0) as usize).min(c.len() - 1);
        c[k] += 1;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_quantile_fit_histogram() {
        assert_eq!(mean(&[1.0, 2.0, 3.0]), 2.0);
        assert!(mean(&[]).is_nan());
        assert_eq!(quantile(&[3.0, 1.0, 2.0, 4.0, 5.0], 0.5), 3.0);
        assert_eq!(quantile(&[0.0, 10.0], 0.25), 2.5);
        let x: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let y: Vec<f64> = x.iter().map(|a| 1.0 + 0.5 * a).collect();
        let f = fit_line(&x, &y).unwrap();
        assert!((f.slope - 0.5).abs() < 1e-12 && (f.intercept - 1.0).abs() < 1e-12);
        assert!(f.slope_se < 1e-12);
        let noisy: Vec<f64> = y
            .iter()
            .enumerate()
            .map(|(k, v)| v + if k % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        assert!(fit_line(&x, &noisy).unwrap().slope_se > 0.0);
        assert!(fit_line(&x[..2], &y[..2]).is_none());
        assert_eq!(
            histogram(&[0.0, 0.5, 0.99, 1.0, 7.0, -1.0], 0.0, 1.0, 2),
            vec![2, 4]
        );
    }
}
