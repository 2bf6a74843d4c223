//! The display units of wearwork's outputs and their factors from SI: every conversion of
//! a value between the SI the model computes in and the unit a file, a report or a
//! terminal shows goes through one of these (no bare `* 1e3` in the code). Which output
//! is in which unit is `runner::store::units` (the run folder's table); this module is
//! at the bottom of the layers, so that every layer can name a unit.

/// A display unit: its symbol, the suffix of a name in it, and the factor from SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// The symbol written in columns.json and the report, e.g. `mm`; `1` for a
    /// dimensionless quantity.
    pub symbol: &'static str,
    /// The suffix of a column or key name in this unit, e.g. `mm` (`g_mm`); empty for a
    /// dimensionless quantity.
    pub suffix: &'static str,
    /// Display value = factor × SI value.
    pub factor: f64,
}

impl Unit {
    /// The value shown in this unit of the SI value `si`: `si × factor`.
    pub fn display(self, si: f64) -> f64 {
        si * self.factor
    }

    /// The SI value of `v` given in this unit: `v × (1 / factor)` (the reciprocal is the
    /// correctly rounded one, so that mW → W is bit for bit `v × 1e-3`).
    pub fn to_si(self, v: f64) -> f64 {
        v * (1.0 / self.factor)
    }
}

/// mW (W̄).
pub const MW: Unit = Unit {
    symbol: "mW",
    suffix: "mw",
    factor: 1e3,
};
/// mm (every length).
pub const MM: Unit = Unit {
    symbol: "mm",
    suffix: "mm",
    factor: 1e3,
};
/// mm³ (wear volumes).
pub const MM3: Unit = Unit {
    symbol: "mm³",
    suffix: "mm3",
    factor: 1e9,
};
/// g (the exciter's masses in words).
pub const G: Unit = Unit {
    symbol: "g",
    suffix: "g",
    factor: 1e3,
};
/// ms (durations in words and timings).
pub const MS: Unit = Unit {
    symbol: "ms",
    suffix: "ms",
    factor: 1e3,
};
/// µs (the operating system's times).
pub const US: Unit = Unit {
    symbol: "µs",
    suffix: "us",
    factor: 1e6,
};
/// ns (timings per step).
pub const NS: Unit = Unit {
    symbol: "ns",
    suffix: "ns",
    factor: 1e9,
};
/// h (a drift stage's and a wear test's durations): display = s / 3600 (to_si is the
/// exact `h × 3600`).
pub const H: Unit = Unit {
    symbol: "h",
    suffix: "h",
    factor: 1.0 / 3600.0,
};
/// Decimal megabytes and gigabytes: bytes per MB and per GB (memory estimates in words).
pub const BYTES_PER_MB: f64 = 1e6;
/// Bytes per (decimal) GB.
pub const BYTES_PER_GB: f64 = 1e9;

/// Degrees of the angle `rad` (radians inside the model, degrees at the edges).
pub fn degrees(rad: f64) -> f64 {
    rad.to_degrees()
}

/// Radians of the angle `deg` given in degrees.
pub fn radians(deg: f64) -> f64 {
    deg.to_radians()
}

/// Degrees (angles).
pub const DEG: Unit = Unit {
    symbol: "°",
    suffix: "deg",
    factor: 1.0,
};
/// Hz (frequencies).
pub const HZ: Unit = Unit {
    symbol: "Hz",
    suffix: "hz",
    factor: 1.0,
};
/// N (forces).
pub const N: Unit = Unit {
    symbol: "N",
    suffix: "n",
    factor: 1.0,
};
/// s (times).
pub const S: Unit = Unit {
    symbol: "s",
    suffix: "s",
    factor: 1.0,
};
/// m/s (speeds).
pub const M_S: Unit = Unit {
    symbol: "m/s",
    suffix: "m_s",
    factor: 1.0,
};
/// kg (masses).
pub const KG: Unit = Unit {
    symbol: "kg",
    suffix: "kg",
    factor: 1.0,
};
/// N/m (stiffnesses).
pub const N_M: Unit = Unit {
    symbol: "N/m",
    suffix: "n_per_m",
    factor: 1.0,
};
/// N·s/m (viscous damping coefficients).
pub const N_S_M: Unit = Unit {
    symbol: "N·s/m",
    suffix: "n_s_per_m",
    factor: 1.0,
};
/// % (a share of a value: the batch-means standard error of W̄ in % of W̄).
pub const PCT: Unit = Unit {
    symbol: "%",
    suffix: "pct",
    factor: 100.0,
};
/// Dimensionless.
pub const ONE: Unit = Unit {
    symbol: "1",
    suffix: "",
    factor: 1.0,
};

#[cfg(test)]
mod tests {
    use super::*;

    /// The conversions are the bare factors bit for bit (what the saved files hold).
    #[test]
    fn conversions_are_the_factors() {
        for x in [0.0, 1.0, 0.1, 317.25, 1e-300, 123456.789, -2.5] {
            assert_eq!(MW.to_si(x), x * 1e-3);
            assert_eq!(MW.display(x), x * 1e3);
            assert_eq!(MM.display(x), x * 1e3);
            assert_eq!(MM3.display(x), x * 1e9);
            assert_eq!(MS.display(x), x * 1e3);
            assert_eq!(NS.display(x), x * 1e9);
            assert_eq!(NS.to_si(x), x * 1e-9);
            assert_eq!(US.to_si(x), x * 1e-6);
            assert_eq!(US.display(x), x * 1e6);
            assert_eq!(H.to_si(x), x * 3600.0);
            assert_eq!(degrees(x), x.to_degrees());
            assert_eq!(radians(x), x.to_radians());
        }
    }
}
