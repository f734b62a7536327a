//! A small seeded generator (xorshift64*: Marsaglia's xorshift with Vigna's multiplier), so that
//! the seeded property tests of every crate draw the same cases for the same seed on every
//! platform and a failure can be replayed from its seed. Not for anything that must be
//! unpredictable.

/// A seeded xorshift64* generator.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed (any, 0 included: the state is mixed and made odd, since a
    /// xorshift state of 0 never leaves 0).
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in [0, 1) (the top 53 bits).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform over `0..n` (0 where `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % (n as u64).max(1)) as usize
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Log-uniform in [a, b) (`a`, `b` positive).
    pub fn log_range(&mut self, a: f64, b: f64) -> f64 {
        let (la, lb) = (libm::log(a), libm::log(b));
        libm::exp(la + (lb - la) * self.unit())
    }

    /// One of `v`, or `None` where it is empty.
    pub fn pick<'a, T>(&mut self, v: &'a [T]) -> Option<&'a T> {
        v.get(self.below(v.len()))
    }

    /// True one time in `one_in` on average (always where `one_in` is 0 or 1).
    pub fn chance(&mut self, one_in: u64) -> bool {
        self.next_u64() % one_in.max(1) == 0
    }

    /// `v` in a uniformly random order (Fisher-Yates).
    pub fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            v.swap(i, self.below(i + 1));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_draws_the_same_numbers_and_others_differ() {
        let draw = |seed| {
            let mut r = Rng::new(seed);
            [r.next_u64(), r.next_u64(), r.next_u64()]
        };
        assert_eq!(draw(7), draw(7));
        assert_ne!(draw(7), draw(8));
        assert_ne!(draw(0)[0], 0, "seed 0 leaves the zero state");
    }

    #[test]
    fn draws_are_uniform_in_their_ranges() {
        let mut r = Rng::new(11);
        let n = 20_000;
        let mut counts = [0usize; 10];
        let mut sum = 0.0;
        for _ in 0..n {
            let u = r.unit();
            assert!((0.0..1.0).contains(&u));
            sum += u;
            counts[r.below(10)] += 1;
            let x = r.range(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&x));
            let y = r.log_range(1e-3, 1e3);
            assert!((1e-3..1e3 * (1.0 + 1e-12)).contains(&y));
        }
        assert!(
            (sum / n as f64 - 0.5).abs() < 0.01,
            "mean {}",
            sum / n as f64
        );
        // each of ten bins holds 2000 +- about 42 (one standard deviation); 5 sigma apart fails
        for c in counts {
            assert!((c as f64 - 2000.0).abs() < 210.0, "{counts:?}");
        }
        assert_eq!(r.below(0), 0);
        assert!(r.pick::<u8>(&[]).is_none());
        assert!(r.chance(1) && r.chance(0));
    }

    #[test]
    fn a_shuffle_keeps_every_element_and_moves_them() {
        let mut r = Rng::new(3);
        let mut v: alloc::vec::Vec<usize> = (0..100).collect();
        r.shuffle(&mut v);
        let moved = v.iter().enumerate().filter(|(i, x)| i != *x).count();
        assert!(moved > 80, "{moved} of 100 moved");
        v.sort_unstable();
        assert!(v.iter().enumerate().all(|(i, x)| i == *x));
    }
}
