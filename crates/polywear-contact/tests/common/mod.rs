//! Shared set-up of the contact crate's integration tests.

use polywear_contact::patch::{StripPatch, TangentialInput};

/// The seed's locomotive tread contact: μ = 0.55, steel (E = 206 GPa, ν = 0.28), the given
/// creepages (ξ, η, φ in 1/m).
pub fn tread_input(creepage: [f64; 3]) -> TangentialInput {
    TangentialInput {
        creepage,
        friction: 0.55,
        shear_modulus_pa: 2.06e11 / (2.0 * 1.28),
        poisson_ratio: 0.28,
    }
}

/// Its Hertz patch: 122 kN, a = 6.5 mm, b = 5.5 mm, 15 strips.
pub fn tread_patch() -> StripPatch {
    StripPatch::hertz(0.0065, 0.0055, 122_000.0, 15)
}
