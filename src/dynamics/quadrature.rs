//! Composite Gauss–Legendre quadrature, for the smooth periodic integrands of the dynamics.

use std::sync::OnceLock;

/// Nodes and weights of the 10-point Gauss–Legendre rule on [−1, 1].
pub struct GaussLegendre {
    nodes: [f64; 10],
    weights: [f64; 10],
}

impl GaussLegendre {
    pub fn get() -> &'static GaussLegendre {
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
    pub fn integrate(&self, f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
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
}
