#[doc = " Wigner D²_{m′m}(R) (Wikipedia/Sakurai convention), rows m′ = −2…2, columns m = −2…2, as `[re, im]` pairs.\n\n Input: the columns `[x\u{302}, ŷ, ω\u{302}]` of F. The result is a quadratic form in the entries, exact for a rotation matrix; a non-orthonormal input is not projected.\n\n Emitted by s2l2-codegen from the derivation in docs/derivations.md; the program was proved equal to it exactly. Live operations: 87 add/sub, 145 mul, 0 neg, 0 div, 0 sin_cos.\n\n Rounding error (proved, docs/bounds.md): for `frame entries in [-1, 1]`, inputs taken as exact f64 numbers and every operation rounded to nearest, each output is within 1.19e-15 (5.34 ulps of the output scale) of the exact value (the generator's bound); Gappa certifies 1.19e-15 (5.34 ulps), docs/gappa.md. No bound outside this domain."]
#[inline]
#[must_use]
#[allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::neg_multiply,
    clippy::let_and_return
)]
pub fn wigner_d2_matrix(cols: [[f64; 3]; 3]) -> [[[f64; 2]; 5]; 5] {
    let [[f00, f10, f20], [f01, f11, f21], [f02, f12, f22]] = cols;
    let t0 = f00;
    let t1 = f01;
    let t2 = f02;
    let t3 = f10;
    let t4 = f11;
    let t5 = f12;
    let t6 = f20;
    let t7 = f21;
    let t8 = f22;
    let t9 = 5.000000000000000000000000000000000000000e-1_f64;
    let t10 = t4 * t9;
    let t11 = t3 * t9;
    let t12 = (-5.000000000000000000000000000000000000000e-1_f64);
    let t13 = t1 * t12;
    let t14 = t11 + t13;
    let t15 = 2.500000000000000000000000000000000000000e-1_f64;
    let t16 = t0 * t15;
    let t17 = t10 + t16;
    let t18 = t0 * t17;
    let t19 = t0 * t14;
    let t20 = t4 * t12;
    let t21 = (-2.500000000000000000000000000000000000000e-1_f64);
    let t22 = t1 * t21;
    let t23 = t11 + t22;
    let t24 = t1 * t23;
    let t25 = t1 * t20;
    let t26 = t3 * t21;
    let t27 = t3 * t26;
    let t28 = t3 * t10;
    let t29 = t4 * t4;
    let t30 = t15 * t29;
    let t31 = t27 + t30;
    let t32 = t24 + t31;
    let t33 = t25 + t28;
    let t34 = t18 + t32;
    let t35 = t19 + t33;
    let t36 = t0 * t9;
    let t37 = t10 + t36;
    let t38 = t2 * t37;
    let t39 = t2 * t14;
    let t40 = t3 * t12;
    let t41 = t1 * t9;
    let t42 = t40 + t41;
    let t43 = t5 * t42;
    let t44 = t5 * t37;
    let t45 = t38 + t43;
    let t46 = t39 + t44;
    let t47 = (-4.082482904638630163662140124509818986609e-1_f64);
    let t48 = t3 * t47;
    let t49 = (-2.041241452319315081831070062254909493304e-1_f64);
    let t50 = t0 * t49;
    let t51 = t0 * t50;
    let t52 = t0 * t48;
    let t53 = t4 * t47;
    let t54 = t1 * t49;
    let t55 = t1 * t54;
    let t56 = t1 * t53;
    let t57 = 8.164965809277260327324280249019637973219e-1_f64;
    let t58 = t5 * t57;
    let t59 = 4.082482904638630163662140124509818986609e-1_f64;
    let t60 = t2 * t59;
    let t61 = t2 * t60;
    let t62 = t2 * t58;
    let t63 = t5 * t5;
    let t64 = t47 * t63;
    let t65 = 2.041241452319315081831070062254909493304e-1_f64;
    let t66 = t29 * t65;
    let t67 = t64 + t66;
    let t68 = t3 * t3;
    let t69 = t65 * t68;
    let t70 = t67 + t69;
    let t71 = t61 + t70;
    let t72 = t55 + t71;
    let t73 = t56 + t62;
    let t74 = t51 + t72;
    let t75 = t52 + t73;
    let t76 = t13 + t40;
    let t77 = t0 * t12;
    let t78 = t10 + t77;
    let t79 = t2 * t78;
    let t80 = t2 * t76;
    let t81 = t11 + t41;
    let t82 = t5 * t81;
    let t83 = t5 * t78;
    let t84 = t79 + t82;
    let t85 = t80 + t83;
    let t86 = t16 + t20;
    let t87 = t0 * t86;
    let t88 = t0 * t81;
    let t89 = t22 + t40;
    let t90 = t1 * t89;
    let t91 = t3 * t20;
    let t92 = t31 + t90;
    let t93 = t25 + t91;
    let t94 = t87 + t92;
    let t95 = t88 + t93;
    let t96 = t6 * t37;
    let t97 = t6 * t14;
    let t98 = t20 + t77;
    let t99 = t7 * t14;
    let t100 = t7 * t98;
    let t101 = t96 + t99;
    let t102 = t97 + t100;
    let t103 = t8 * t37;
    let t104 = t8 * t14;
    let t105 = t7 * t12;
    let t106 = t6 * t9;
    let t107 = t2 * t106;
    let t108 = t2 * t105;
    let t109 = t7 * t9;
    let t110 = t5 * t109;
    let t111 = t5 * t106;
    let t112 = t107 + t110;
    let t113 = t108 + t111;
    let t114 = t103 + t112;
    let t115 = t104 + t113;
    let t116 = t0 * t47;
    let t117 = t6 * t116;
    let t118 = t6 * t48;
    let t119 = t1 * t47;
    let t120 = t7 * t119;
    let t121 = t7 * t53;
    let t122 = t2 * t57;
    let t123 = t8 * t122;
    let t124 = t8 * t58;
    let t125 = t120 + t123;
    let t126 = t121 + t124;
    let t127 = t117 + t125;
    let t128 = t118 + t126;
    let t129 = t8 * t78;
    let t130 = t8 * t76;
    let t131 = t6 * t12;
    let t132 = t2 * t131;
    let t133 = t5 * t131;
    let t134 = t110 + t132;
    let t135 = t108 + t133;
    let t136 = t129 + t134;
    let t137 = t130 + t135;
    let t138 = t20 + t36;
    let t139 = t6 * t138;
    let t140 = t6 * t81;
    let t141 = t7 * t76;
    let t142 = t7 * t138;
    let t143 = t139 + t141;
    let t144 = t140 + t142;
    let t145 = t1 * t59;
    let t146 = t0 * t145;
    let t147 = t4 * t59;
    let t148 = t3 * t49;
    let t149 = t3 * t148;
    let t150 = t3 * t147;
    let t151 = (-8.164965809277260327324280249019637973219e-1_f64);
    let t152 = t7 * t151;
    let t153 = t6 * t59;
    let t154 = t6 * t153;
    let t155 = t6 * t152;
    let t156 = t7 * t7;
    let t157 = t47 * t156;
    let t158 = t66 + t157;
    let t159 = t1 * t1;
    let t160 = t65 * t159;
    let t161 = t158 + t160;
    let t162 = t154 + t161;
    let t163 = t149 + t162;
    let t164 = t150 + t155;
    let t165 = t51 + t163;
    let t166 = t146 + t164;
    let t167 = t2 * t116;
    let t168 = t2 * t145;
    let t169 = t5 * t48;
    let t170 = t5 * t147;
    let t171 = t6 * t57;
    let t172 = t8 * t171;
    let t173 = t8 * t152;
    let t174 = t169 + t172;
    let t175 = t170 + t173;
    let t176 = t167 + t174;
    let t177 = t168 + t175;
    let t178 = t8 * t8;
    let t179 = 6.666666666666666666666666666666666666666e-1_f64;
    let t180 = t178 * t179;
    let t181 = (-3.333333333333333333333333333333333333333e-1_f64);
    let t182 = t156 * t181;
    let t183 = t180 + t182;
    let t184 = t6 * t6;
    let t185 = t181 * t184;
    let t186 = t183 + t185;
    let t187 = t63 * t181;
    let t188 = t186 + t187;
    let t189 = 1.666666666666666666666666666666666666666e-1_f64;
    let t190 = t29 * t189;
    let t191 = t188 + t190;
    let t192 = t68 * t189;
    let t193 = t191 + t192;
    let t194 = t2 * t2;
    let t195 = t181 * t194;
    let t196 = t193 + t195;
    let t197 = t159 * t189;
    let t198 = t196 + t197;
    let t199 = t0 * t0;
    let t200 = t189 * t199;
    let t201 = t198 + t200;
    let t202 = t0 * t59;
    let t203 = t2 * t202;
    let t204 = t3 * t59;
    let t205 = t5 * t204;
    let t206 = t6 * t151;
    let t207 = t8 * t206;
    let t208 = t205 + t207;
    let t209 = t203 + t208;
    let t210 = t0 * t119;
    let t211 = t3 * t53;
    let t212 = t7 * t57;
    let t213 = t6 * t212;
    let t214 = t211 + t213;
    let t215 = t210 + t214;
    let t216 = t6 * t78;
    let t217 = t7 * t81;
    let t218 = t216 + t217;
    let t219 = t8 * t81;
    let t220 = t2 * t109;
    let t221 = t111 + t220;
    let t222 = t219 + t221;
    let t223 = t6 * t202;
    let t224 = t7 * t145;
    let t225 = t2 * t151;
    let t226 = t8 * t225;
    let t227 = t224 + t226;
    let t228 = t223 + t227;
    let t229 = t8 * t42;
    let t230 = t133 + t220;
    let t231 = t229 + t230;
    let t232 = t6 * t98;
    let t233 = t7 * t42;
    let t234 = t232 + t233;
    let t235 = t0 * t76;
    let t236 = t1 * t10;
    let t237 = t28 + t236;
    let t238 = t235 + t237;
    let t239 = t2 * t138;
    let t240 = t5 * t76;
    let t241 = t239 + t240;
    let t242 = t0 * t204;
    let t243 = t1 * t147;
    let t244 = t5 * t151;
    let t245 = t2 * t244;
    let t246 = t243 + t245;
    let t247 = t242 + t246;
    let t248 = t2 * t98;
    let t249 = t5 * t14;
    let t250 = t248 + t249;
    let t251 = t0 * t42;
    let t252 = t91 + t236;
    let t253 = t251 + t252;
    let t254 = 0.0_f64;
    [
        [[t34, t35], [t45, t46], [t74, t75], [t84, t85], [t94, t95]],
        [
            [t101, t102],
            [t114, t115],
            [t127, t128],
            [t136, t137],
            [t143, t144],
        ],
        [
            [t165, t166],
            [t176, t177],
            [t201, t254],
            [t209, t177],
            [t165, t215],
        ],
        [
            [t218, t144],
            [t136, t222],
            [t228, t128],
            [t114, t231],
            [t234, t102],
        ],
        [
            [t94, t238],
            [t241, t85],
            [t74, t247],
            [t250, t46],
            [t34, t253],
        ],
    ]
}
