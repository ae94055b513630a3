//! Progress of an iteration towards its tolerance: the stall tests of the flow
//! controller (limiter freeze, LU-SGS hand-over, stall watch) and of LOBPCG's
//! rounding floor.

/// The lowest residual of a stretch of iterations and the iterations since it last
/// halved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Halving {
    best: f64,
    since: usize,
}

impl Default for Halving {
    fn default() -> Self {
        Self::from(f64::INFINITY)
    }
}

impl From<f64> for Halving {
    /// A stretch that starts at `best`.
    fn from(best: f64) -> Self {
        Self { best, since: 0 }
    }
}

impl Halving {
    /// Records `residual`; returns the iterations since the best residual last halved.
    pub fn note(&mut self, residual: f64) -> usize {
        if residual < 0.5 * self.best {
            *self = Self::from(residual);
        } else {
            self.since += 1;
        }
        self.since
    }

    /// The lowest residual that halved the one before it.
    pub fn best(&self) -> f64 {
        self.best
    }
}

#[cfg(test)]
mod tests {
    use super::Halving;

    #[test]
    fn counts_the_iterations_since_the_residual_last_halved() {
        let mut h = Halving::default();
        assert_eq!(h.note(1.0), 0);
        assert_eq!(h.note(0.6), 1);
        assert_eq!(h.note(0.51), 2);
        assert_eq!(h.note(0.49), 0);
        assert_eq!(h.best(), 0.49);
        assert_eq!(h.note(f64::NAN), 1);
    }
}
