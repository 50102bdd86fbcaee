//! Composite Gauss–Legendre quadrature, for the smooth periodic integrands of the dynamics.

use std::sync::OnceLock;

/// Nodes and weights of the 10-point Gauss–Legendre rule on [−1, 1].
pub(crate) struct GaussLegendre {
    nodes: [f64; 10],
    weights: [f64; 10],
}

impl GaussLegendre {
    pub(crate) fn get() -> &'static GaussLegendre {
        static RULE: OnceLock<GaussLegendre> = OnceLock::new();
        RULE.get_or_init(|| Self::new(10))
    }

    /// Newton's method on the Legendre polynomial P_n from Chebyshev starting points.
    fn new(n: usize) -> Self {
        let mut nodes = [0.0; 10];
        let mut weights = [0.0; 10];
        for i in 0..n {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / derivative;
                x -= step;
                if step.abs() < 1e-17 {
                    break;
                }
            }
            nodes[i] = x;
            weights[i] = 2.0 / ((1.0 - x * x) * derivative * derivative);
        }
        Self { nodes, weights }
    }

    /// ∫ f over [a, b] with `panels` equal panels.
    pub(crate) fn integrate(&self, f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
        let width = (b - a) / panels as f64;
        let half = 0.5 * width;
        let mut total = 0.0;
        for panel in 0..panels {
            let mid = a + (panel as f64 + 0.5) * width;
            let mut sum = 0.0;
            for (x, w) in self.nodes.iter().zip(&self.weights) {
                sum += w * f(mid + half * x);
            }
            total += sum * half;
        }
        total
    }
}

/// Chebyshev nodes per panel of a [`PiecewiseIntegral`].
const CHEBYSHEV_NODES: usize = 20;

/// The running integral ∫ₐᵗ f of a smooth function on [a, b], stored as a Chebyshev series of
/// the antiderivative on each of `panels` equal panels: evaluation costs one short Clenshaw sum,
/// with the accuracy of a degree-19 fit on each panel.
#[derive(Debug, Clone)]
pub(crate) struct PiecewiseIntegral {
    start: f64,
    width: f64,
    /// The integral up to each panel's start, and the antiderivative's coefficients on it.
    panels: Vec<(f64, [f64; CHEBYSHEV_NODES + 1])>,
}

impl PiecewiseIntegral {
    pub(crate) fn new(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> Self {
        let n = CHEBYSHEV_NODES;
        let width = (b - a) / panels as f64;
        let mut table = Vec::with_capacity(panels);
        let mut total = 0.0;
        // The nodes and the cosines of the fit are the same on every panel: computed once (a
        // table of 16 384 panels spent most of its time in cos otherwise).
        let nodes: [f64; CHEBYSHEV_NODES] =
            std::array::from_fn(|j| (std::f64::consts::PI * (j as f64 + 0.5) / n as f64).cos());
        let cosines: [[f64; CHEBYSHEV_NODES]; CHEBYSHEV_NODES] = std::array::from_fn(|k| {
            std::array::from_fn(|j| {
                (std::f64::consts::PI * k as f64 * (j as f64 + 0.5) / n as f64).cos()
            })
        });
        for panel in 0..panels {
            let mid = a + (panel as f64 + 0.5) * width;
            let half = 0.5 * width;
            let values: [f64; CHEBYSHEV_NODES] = std::array::from_fn(|j| f(mid + half * nodes[j]));
            // f ≈ c0/2 + Σ c_k T_k(x) on x ∈ [−1, 1].
            let mut c = [0.0; CHEBYSHEV_NODES + 2];
            for (k, ck) in c.iter_mut().take(n).enumerate() {
                let sum: f64 = values.iter().zip(&cosines[k]).map(|(v, cos)| v * cos).sum();
                *ck = 2.0 * sum / n as f64;
            }
            // ∫ from −1: C_k = (c_{k−1} − c_{k+1}) / 2k, scaled by dt/dx = half, and C_0 so
            // that the antiderivative is 0 at x = −1.
            let mut big = [0.0; CHEBYSHEV_NODES + 1];
            for k in 1..=n {
                big[k] = half * (c[k - 1] - c[k + 1]) / (2.0 * k as f64);
            }
            let alternating: f64 = (1..=n)
                .map(|k| if k % 2 == 1 { big[k] } else { -big[k] })
                .sum();
            big[0] = 2.0 * alternating;
            table.push((total, big));
            total += clenshaw(&big, 1.0);
        }
        Self {
            start: a,
            width,
            panels: table,
        }
    }

    /// ∫ₐᵗ f, for t in [a, b].
    pub(crate) fn at(&self, t: f64) -> f64 {
        let position = (t - self.start) / self.width;
        let index = (position.floor().max(0.0) as usize).min(self.panels.len() - 1);
        let x = 2.0 * (position - index as f64) - 1.0;
        let (before, coefficients) = &self.panels[index];
        before + clenshaw(coefficients, x)
    }

    /// ∫ₐᵇ f.
    pub(crate) fn total(&self) -> f64 {
        self.at(self.start + self.width * self.panels.len() as f64)
    }
}

/// c0/2 + Σ c_k T_k(x).
fn clenshaw(c: &[f64], x: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ck in c.iter().skip(1).rev() {
        let b0 = 2.0 * x * b1 - b2 + ck;
        b2 = b1;
        b1 = b0;
    }
    x * b1 - b2 + 0.5 * c[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_and_cosines() {
        let rule = GaussLegendre::get();
        // Exact for degree 19.
        let p = rule.integrate(|x| x.powi(19) + 3.0 * x.powi(8), 0.0, 1.0, 1);
        assert!((p - (1.0 / 20.0 + 3.0 / 9.0)).abs() < 4e-15);
        let c = rule.integrate(f64::cos, 0.0, 10.0, 8);
        assert!((c - 10f64.sin()).abs() < 1e-14);
    }

    #[test]
    fn piecewise_integral_matches_the_antiderivative() {
        let f = |t: f64| (3.0 * t).cos() + 0.5 * t;
        let table = PiecewiseIntegral::new(f, -1.0, 4.0, 8);
        for i in 0..=500 {
            let t = -1.0 + 5.0 * i as f64 / 500.0;
            let exact = ((3.0 * t).sin() - (-3.0f64).sin()) / 3.0 + 0.25 * (t * t - 1.0);
            assert!(
                (table.at(t) - exact).abs() < 1e-14,
                "t = {t}: {} vs {exact}",
                table.at(t)
            );
        }
    }
}
