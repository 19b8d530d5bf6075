#[doc = " Spin-2 spherical harmonics ₂Y₂ₘ(F), m = −2…2, as `[re, im]` pairs.\n\n Input: a quaternion `[q0, q1, q2, q3]` (scalar first), F = R(q/|q|): any non-zero finite q is accepted and the result is that of q/|q| (q and −q agree); q = 0 gives NaN.\n\n Emitted by s2l2-codegen from the derivation in docs/derivations.md; the program was proved equal to it exactly. Live operations: 25 add/sub, 61 mul, 3 neg, 1 div, 0 sin_cos.\n\n Rounding error (proved, docs/bounds.md): for `q0..q3 in [-1, 1], q.q in [1 - 2^-10, 1 + 2^-10]`, inputs taken as exact f32 numbers and every operation rounded to nearest, each output is within 7.97e-7 (10.60 ulps of the output scale) of the exact value (the generator's bound); Gappa certifies 6.96e-6 (92.45 ulps), docs/gappa.md. No bound outside this domain."]
#[inline]
#[must_use]
#[allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::neg_multiply,
    clippy::let_and_return
)]
pub fn sh2_quaternion(q: [f32; 4]) -> [[f32; 2]; 5] {
    let [q0, q1, q2, q3] = q;
    let t0 = q0;
    let t1 = q1;
    let t2 = q2;
    let t3 = q3;
    let t6 = t0 * t0;
    let t7 = t3 * t3;
    let t8 = t2 * t2;
    let t9 = t1 * t1;
    let t12 = 6.307831305050400120617873805914209866484e-1_f32;
    let t13 = t0 * t3;
    let t14 = -t13;
    let t15 = t6 - t7;
    let t16 = t14 - t13;
    let t17 = t15 * t15;
    let t18 = t16 * t16;
    let t19 = t15 * t16;
    let t20 = t17 - t18;
    let t21 = t19 + t19;
    let t22 = t12 * t20;
    let t23 = t12 * t21;
    let t24 = (-1.261566261010080024123574761182841973296e0_f32);
    let t25 = t0 * t15;
    let t26 = t3 * t16;
    let t28 = t3 * t15;
    let t30 = t0 * t16;
    let t31 = t25 + t26;
    let t32 = t30 - t28;
    let t33 = t2 * t31;
    let t34 = t1 * t32;
    let t36 = t1 * t31;
    let t38 = t2 * t32;
    let t39 = t33 + t34;
    let t40 = t38 - t36;
    let t41 = t24 * t39;
    let t42 = t24 * t40;
    let t43 = 1.545096808092758321368770941245955652344e0_f32;
    let t44 = t2 * t15;
    let t45 = t1 * t16;
    let t47 = t1 * t15;
    let t49 = t2 * t16;
    let t50 = t44 + t45;
    let t51 = t49 - t47;
    let t52 = t2 * t50;
    let t53 = t1 * t51;
    let t55 = t1 * t50;
    let t57 = t2 * t51;
    let t58 = t52 + t53;
    let t59 = t57 - t55;
    let t60 = t43 * t58;
    let t61 = t43 * t59;
    let t62 = t0 * t2;
    let t63 = t1 * t3;
    let t64 = t0 * t1;
    let t65 = -t64;
    let t66 = t2 * t3;
    let t68 = t62 - t63;
    let t69 = t65 - t66;
    let t70 = t2 * t68;
    let t71 = t1 * t69;
    let t73 = t1 * t68;
    let t75 = t2 * t69;
    let t76 = t70 + t71;
    let t77 = t75 - t73;
    let t78 = t2 * t76;
    let t79 = t1 * t77;
    let t81 = t1 * t76;
    let t83 = t2 * t77;
    let t84 = t78 + t79;
    let t85 = t83 - t81;
    let t86 = t24 * t84;
    let t87 = t24 * t85;
    let t88 = t1 * t2;
    let t89 = -t88;
    let t90 = t8 - t9;
    let t91 = t89 - t88;
    let t92 = t90 * t90;
    let t93 = t91 * t91;
    let t94 = t90 * t91;
    let t95 = t92 - t93;
    let t96 = t94 + t94;
    let t97 = t12 * t95;
    let t98 = t12 * t96;
    let t99 = t6 + t9;
    let t100 = t7 + t8;
    let t101 = t99 + t100;
    let t102 = t101 * t101;
    let t103 = 1.0 / t102;
    let t104 = t22 * t103;
    let t105 = t23 * t103;
    let t106 = t41 * t103;
    let t107 = t42 * t103;
    let t108 = t60 * t103;
    let t109 = t61 * t103;
    let t110 = t86 * t103;
    let t111 = t87 * t103;
    let t112 = t97 * t103;
    let t113 = t98 * t103;
    [
        [t104, t105],
        [t106, t107],
        [t108, t109],
        [t110, t111],
        [t112, t113],
    ]
}
