//! The published numbers sweptwing is compared against.

/// One row of Eken & Kaya (2015), Table 2: linear flutter speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table2Row {
    /// Sweep angle Λ, degrees.
    pub sweep_deg: f64,
    /// Barmby's (1950) measured flutter speed divided by b ω_α (the table's second column).
    pub barmby_speed: f64,
    /// Barmby's measured flutter speed, m/s.
    pub barmby_m_s: f64,
    /// The paper's flutter speed with C_Lα = 2π, m/s (column U¹).
    pub two_pi_m_s: f64,
    /// The paper's flutter speed with the 3-D lift slope, m/s (column U²).
    pub three_d_m_s: f64,
}

/// Eken & Kaya (2015), Table 2, as printed.
pub const TABLE2: [Table2Row; 4] = [
    Table2Row { sweep_deg: 0.0, barmby_speed: 3.64, barmby_m_s: 102.372, two_pi_m_s: 95.7447, three_d_m_s: 103.422 },
    Table2Row { sweep_deg: 30.0, barmby_speed: 3.73, barmby_m_s: 105.054, two_pi_m_s: 96.1668, three_d_m_s: 104.908 },
    Table2Row { sweep_deg: 45.0, barmby_speed: 4.32, barmby_m_s: 121.595, two_pi_m_s: 108.972, three_d_m_s: 121.046 },
    Table2Row { sweep_deg: 60.0, barmby_speed: 5.56, barmby_m_s: 156.464, two_pi_m_s: 136.243, three_d_m_s: 156.057 },
];

/// Goland (1945), the Goland wing's flutter speed, m/s, as the literature quotes it (preset
/// `goland`).
pub const GOLAND_1945_SPEED_M_S: f64 = 137.2;
/// Goland (1945), the Goland wing's flutter frequency, rad/s.
pub const GOLAND_1945_FREQUENCY_RAD_S: f64 = 70.7;
/// Patil, Hodges & Cesnik (2001), the HALE wing's flutter speed, m/s (geometrically exact beam,
/// finite-state aerodynamics; preset `hale-patil-2001`).
pub const PATIL_2001_SPEED_M_S: f64 = 32.21;
/// Patil, Hodges & Cesnik (2001), the HALE wing's flutter frequency, rad/s.
pub const PATIL_2001_FREQUENCY_RAD_S: f64 = 22.61;
/// Lee, Gong & Wong (1997), the linear flutter speed U*_L of their typical section (preset
/// `lee-1997`), to the four decimals quoted.
pub const LEE_1997_FLUTTER_SPEED: f64 = 6.2851;
/// Lee, Gong & Wong (1997): two stable limit cycles coexist roughly between these speed ratios
/// U/U_L (the lower and the upper fold of the branch), as quoted.
pub const LEE_1997_BISTABLE: (f64, f64) = (1.85, 2.35);
