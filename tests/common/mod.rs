//! Shared test helpers: a deterministic random source and an independent reference
//! integrator.

pub mod reference;

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny deterministic generator, so tests need no
/// extra dependency and always see the same conditions.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Log-uniform in `[lo, hi)`.
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.uniform(lo.ln(), hi.ln()).exp()
    }
}

/// The SLIP with mass `m`, leg length `l0`, gravity `g` and dimensionless stiffness
/// `κ = k l0 / (m g)` (the quantity the test ranges are written in).
pub fn slip_with_dimensionless_stiffness(
    m: f64,
    l0: f64,
    g: f64,
    kappa: f64,
) -> slipmap::SlipParams {
    slipmap::SlipParams::builder(kappa * m * g / l0)
        .mass(m)
        .leg_length(l0)
        .gravity(g)
        .build()
        .unwrap()
}
