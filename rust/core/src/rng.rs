//! The crate's one seeded random-number source, for the simulator's sensors,
//! the teacher's plan, the synthetic datasets, the tests and the benches:
//! SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number
//! generators") for the bits and the Box–Muller transform (Box & Muller
//! 1958) for normals. It is dependency-free and its streams are fixed by this
//! file alone, so two runs with one seed agree bit for bit on every build and
//! every version of every dependency (a general-purpose crate's `StdRng`
//! makes no such promise across releases). It allocates nothing.
//!
//! ```
//! use segreplay::rng::Rng;
//! let (mut a, mut b) = (Rng::new(7), Rng::new(7));
//! let x: Vec<f64> = (0..4).map(|_| a.normal()).collect();
//! let y: Vec<f64> = (0..4).map(|_| b.normal()).collect();
//! assert_eq!(x, y);
//! assert!((0..1000).map(|_| a.uniform()).all(|u| u > 0.0 && u <= 1.0));
//! ```

/// A seeded generator (SplitMix64 + Box–Muller, see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Rng {
    state: u64,
    /// The second normal of the last Box–Muller pair, not yet returned.
    spare: Option<f64>,
}

/// `2⁻⁵³`: the spacing of the 53-bit uniform grid.
const EPSILON_53: f64 = 1.0 / (1u64 << 53) as f64;

impl Rng {
    /// A generator for `seed` (any value, 0 included).
    pub fn new(seed: u64) -> Rng {
        Rng {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform sample in `(0, 1]` (never 0, so `ln` of it is finite), on
    /// the grid of `2⁻⁵³`.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) * EPSILON_53
    }

    /// A uniform sample in `[−1, 1)`, on the grid of `2⁻⁵²`.
    pub fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 * EPSILON_53) - 1.0
    }

    /// A standard normal sample. Box–Muller makes two from two uniforms; the
    /// second is kept for the next call.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let phi = std::f64::consts::TAU * v;
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }

    /// `sigma` times a standard normal sample; no draw when `sigma == 0`
    /// (an ideal sensor leaves the stream of the others unchanged).
    pub fn scaled(&mut self, sigma: f64) -> f64 {
        if sigma == 0.0 {
            0.0
        } else {
            sigma * self.normal()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Rng;

    /// SplitMix64's published outputs for seed 1234567 (Rosetta Code's
    /// "Pseudo-random numbers/Splitmix64" task, from Vigna's `splitmix64.c`).
    #[test]
    fn bits_match_the_reference_implementation() {
        let mut r = Rng::new(1_234_567);
        let want: [u64; 5] = [
            6_457_827_717_110_365_317,
            3_203_168_211_198_807_973,
            9_817_491_932_198_370_423,
            4_593_380_528_125_082_431,
            16_408_922_859_458_223_821,
        ];
        for w in want {
            assert_eq!(r.next_u64(), w);
        }
    }

    #[test]
    fn uniform_and_symmetric_share_the_bits() {
        let (mut a, mut b) = (Rng::new(3), Rng::new(3));
        for _ in 0..1000 {
            let (u, s) = (a.uniform(), b.symmetric());
            assert!(u > 0.0 && u <= 1.0 && (-1.0..1.0).contains(&s));
            // Both are the same 53 bits: u = (m + 1) 2⁻⁵³, s = 2 m 2⁻⁵³ − 1.
            assert_eq!(2.0 * u - 2.0 * super::EPSILON_53 - 1.0, s);
        }
    }
}
