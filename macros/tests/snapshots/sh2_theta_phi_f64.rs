#[doc = " Spin-2 spherical harmonics ₂Y₂ₘ(F), m = −2…2, as `[re, im]` pairs.\n\n Input: θ, φ (the θφ frame field F = R_z(φ) R_y(θ), i.e. ψ = 0).\n\n Emitted by s2l2-codegen from the derivation in docs/derivations.md; the program was proved equal to it exactly. Live operations: 3 add/sub, 27 mul, 2 neg, 0 div, 2 sin_cos.\n\n Rounding error (proved, docs/bounds.md): for `theta, phi in [-2^20, 2^20]; sin_cos within 1 ulp of the exact values (assumed)`, inputs taken as exact f64 numbers and every operation rounded to nearest, each output is within 1.34e-15 (9.53 ulps of the output scale) of the exact value (the generator's bound); Gappa certifies 2.76e-15 (19.67 ulps), docs/gappa.md. No bound outside this domain."]
#[inline]
#[must_use]
#[allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::neg_multiply,
    clippy::let_and_return
)]
pub fn sh2_theta_phi(theta: f64, phi: f64) -> [[f64; 2]; 5] {
    let t0 = crate::math::sin_cos(theta * 0.5);
    let t1 = t0.0;
    let t2 = t0.1;
    let t3 = crate::math::sin_cos(phi);
    let t4 = t3.0;
    let t5 = t3.1;
    let t6 = t2 * t2;
    let t7 = t6 * t6;
    let t8 = 6.307831305050400120617873805914209866484e-1_f64;
    let t9 = t7 * t8;
    let t11 = t5 * t5;
    let t12 = t4 * t4;
    let t13 = t4 * t5;
    let t14 = -t13;
    let t15 = t11 - t12;
    let t16 = t14 - t13;
    let t17 = t9 * t15;
    let t18 = t9 * t16;
    let t19 = t2 * t6;
    let t20 = t1 * t19;
    let t21 = (-1.261566261010080024123574761182841973296e0_f64);
    let t22 = t20 * t21;
    let t23 = t5 * t22;
    let t24 = t4 * t22;
    let t25 = -t24;
    let t26 = t1 * t6;
    let t27 = t1 * t26;
    let t28 = 1.545096808092758321368770941245955652344e0_f64;
    let t29 = t27 * t28;
    let t30 = t1 * t2;
    let t31 = t1 * t30;
    let t32 = t1 * t31;
    let t33 = t21 * t32;
    let t34 = t5 * t33;
    let t35 = t4 * t33;
    let t36 = t1 * t1;
    let t37 = t36 * t36;
    let t38 = t8 * t37;
    let t39 = t13 + t13;
    let t40 = t15 * t38;
    let t41 = t38 * t39;
    let t42 = 0.0_f64;
    [[t17, t18], [t23, t25], [t29, t42], [t34, t35], [t40, t41]]
}
