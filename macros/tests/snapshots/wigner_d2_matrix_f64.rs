#[doc = " Wigner D²_{m′m}(R) (Wikipedia/Sakurai convention), rows m′ = −2…2, columns m = −2…2, as `[re, im]` pairs.\n\n Input: the columns `[x\u{302}, ŷ, ω\u{302}]` of F. The result is a quadratic form in the entries, exact for a rotation matrix; a non-orthonormal input is not projected.\n\n Emitted by s2l2-codegen from the derivation in docs/derivations.md; the program was proved equal to it exactly. Live operations: 107 add/sub, 152 mul, 0 neg, 0 div, 0 sin_cos."]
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
    let t9 = t4 * t4;
    let t10 = 2.500000000000000000000000000000000000000e-1_f64;
    let t11 = t9 * t10;
    let t12 = t3 * t4;
    let t13 = 5.000000000000000000000000000000000000000e-1_f64;
    let t14 = t12 * t13;
    let t15 = t3 * t3;
    let t16 = (-2.500000000000000000000000000000000000000e-1_f64);
    let t17 = t15 * t16;
    let t18 = t11 + t17;
    let t19 = t1 * t4;
    let t20 = (-5.000000000000000000000000000000000000000e-1_f64);
    let t21 = t19 * t20;
    let t22 = t14 + t21;
    let t23 = t1 * t3;
    let t24 = t13 * t23;
    let t25 = t18 + t24;
    let t26 = t1 * t1;
    let t27 = t16 * t26;
    let t28 = t25 + t27;
    let t29 = t0 * t4;
    let t30 = t13 * t29;
    let t31 = t28 + t30;
    let t32 = t0 * t3;
    let t33 = t13 * t32;
    let t34 = t22 + t33;
    let t35 = t0 * t1;
    let t36 = t20 * t35;
    let t37 = t34 + t36;
    let t38 = t0 * t0;
    let t39 = t10 * t38;
    let t40 = t31 + t39;
    let t41 = t4 * t5;
    let t42 = t13 * t41;
    let t43 = t3 * t5;
    let t44 = t20 * t43;
    let t45 = t2 * t4;
    let t46 = t13 * t45;
    let t47 = t44 + t46;
    let t48 = t2 * t3;
    let t49 = t13 * t48;
    let t50 = t42 + t49;
    let t51 = t1 * t5;
    let t52 = t13 * t51;
    let t53 = t47 + t52;
    let t54 = t1 * t2;
    let t55 = t20 * t54;
    let t56 = t50 + t55;
    let t57 = t0 * t5;
    let t58 = t13 * t57;
    let t59 = t56 + t58;
    let t60 = t0 * t2;
    let t61 = t13 * t60;
    let t62 = t53 + t61;
    let t63 = t5 * t5;
    let t64 = (-4.082482904638630163662140124509818986609e-1_f64);
    let t65 = t63 * t64;
    let t66 = 2.041241452319315081831070062254909493304e-1_f64;
    let t67 = t9 * t66;
    let t68 = t65 + t67;
    let t69 = t15 * t66;
    let t70 = t68 + t69;
    let t71 = t2 * t5;
    let t72 = 8.164965809277260327324280249019637973219e-1_f64;
    let t73 = t71 * t72;
    let t74 = t2 * t2;
    let t75 = 4.082482904638630163662140124509818986609e-1_f64;
    let t76 = t74 * t75;
    let t77 = t70 + t76;
    let t78 = t19 * t64;
    let t79 = t73 + t78;
    let t80 = (-2.041241452319315081831070062254909493304e-1_f64);
    let t81 = t26 * t80;
    let t82 = t77 + t81;
    let t83 = t32 * t64;
    let t84 = t79 + t83;
    let t85 = t38 * t80;
    let t86 = t82 + t85;
    let t87 = t13 * t43;
    let t88 = t46 + t87;
    let t89 = t20 * t48;
    let t90 = t42 + t89;
    let t91 = t52 + t88;
    let t92 = t55 + t90;
    let t93 = t20 * t57;
    let t94 = t92 + t93;
    let t95 = t20 * t60;
    let t96 = t91 + t95;
    let t97 = t12 * t20;
    let t98 = t21 + t97;
    let t99 = t20 * t23;
    let t100 = t18 + t99;
    let t101 = t27 + t100;
    let t102 = t20 * t29;
    let t103 = t101 + t102;
    let t104 = t33 + t98;
    let t105 = t13 * t35;
    let t106 = t104 + t105;
    let t107 = t39 + t103;
    let t108 = t4 * t7;
    let t109 = t20 * t108;
    let t110 = t4 * t6;
    let t111 = t13 * t110;
    let t112 = t3 * t7;
    let t113 = t13 * t112;
    let t114 = t111 + t113;
    let t115 = t3 * t6;
    let t116 = t13 * t115;
    let t117 = t109 + t116;
    let t118 = t1 * t7;
    let t119 = t20 * t118;
    let t120 = t114 + t119;
    let t121 = t1 * t6;
    let t122 = t20 * t121;
    let t123 = t117 + t122;
    let t124 = t0 * t7;
    let t125 = t20 * t124;
    let t126 = t123 + t125;
    let t127 = t0 * t6;
    let t128 = t13 * t127;
    let t129 = t120 + t128;
    let t130 = t5 * t7;
    let t131 = t13 * t130;
    let t132 = t5 * t6;
    let t133 = t13 * t132;
    let t134 = t4 * t8;
    let t135 = t13 * t134;
    let t136 = t131 + t135;
    let t137 = t3 * t8;
    let t138 = t13 * t137;
    let t139 = t133 + t138;
    let t140 = t2 * t7;
    let t141 = t20 * t140;
    let t142 = t139 + t141;
    let t143 = t2 * t6;
    let t144 = t13 * t143;
    let t145 = t136 + t144;
    let t146 = t1 * t8;
    let t147 = t20 * t146;
    let t148 = t142 + t147;
    let t149 = t0 * t8;
    let t150 = t13 * t149;
    let t151 = t145 + t150;
    let t152 = t5 * t8;
    let t153 = t72 * t152;
    let t154 = t64 * t108;
    let t155 = t153 + t154;
    let t156 = t64 * t115;
    let t157 = t155 + t156;
    let t158 = t2 * t8;
    let t159 = t72 * t158;
    let t160 = t64 * t118;
    let t161 = t159 + t160;
    let t162 = t64 * t127;
    let t163 = t161 + t162;
    let t164 = t20 * t132;
    let t165 = t20 * t137;
    let t166 = t164 + t165;
    let t167 = t141 + t166;
    let t168 = t20 * t143;
    let t169 = t136 + t168;
    let t170 = t147 + t167;
    let t171 = t20 * t149;
    let t172 = t169 + t171;
    let t173 = t20 * t110;
    let t174 = t20 * t112;
    let t175 = t173 + t174;
    let t176 = t119 + t175;
    let t177 = t13 * t121;
    let t178 = t117 + t177;
    let t179 = t13 * t124;
    let t180 = t178 + t179;
    let t181 = t128 + t176;
    let t182 = t7 * t7;
    let t183 = t64 * t182;
    let t184 = t6 * t7;
    let t185 = (-8.164965809277260327324280249019637973219e-1_f64);
    let t186 = t184 * t185;
    let t187 = t6 * t6;
    let t188 = t75 * t187;
    let t189 = t183 + t188;
    let t190 = t67 + t189;
    let t191 = t12 * t75;
    let t192 = t186 + t191;
    let t193 = t15 * t80;
    let t194 = t190 + t193;
    let t195 = t26 * t66;
    let t196 = t194 + t195;
    let t197 = t35 * t75;
    let t198 = t192 + t197;
    let t199 = t85 + t196;
    let t200 = t7 * t8;
    let t201 = t185 * t200;
    let t202 = t6 * t8;
    let t203 = t72 * t202;
    let t204 = t41 * t75;
    let t205 = t201 + t204;
    let t206 = t43 * t64;
    let t207 = t203 + t206;
    let t208 = t54 * t75;
    let t209 = t205 + t208;
    let t210 = t60 * t64;
    let t211 = t207 + t210;
    let t212 = t8 * t8;
    let t213 = 6.666666666666666666666666666666666666666e-1_f64;
    let t214 = t212 * t213;
    let t215 = (-3.333333333333333333333333333333333333333e-1_f64);
    let t216 = t182 * t215;
    let t217 = t214 + t216;
    let t218 = t187 * t215;
    let t219 = t217 + t218;
    let t220 = t63 * t215;
    let t221 = t219 + t220;
    let t222 = 1.666666666666666666666666666666666666666e-1_f64;
    let t223 = t9 * t222;
    let t224 = t221 + t223;
    let t225 = t15 * t222;
    let t226 = t224 + t225;
    let t227 = t74 * t215;
    let t228 = t226 + t227;
    let t229 = t26 * t222;
    let t230 = t228 + t229;
    let t231 = t38 * t222;
    let t232 = t230 + t231;
    let t233 = t185 * t202;
    let t234 = t43 * t75;
    let t235 = t233 + t234;
    let t236 = t60 * t75;
    let t237 = t235 + t236;
    let t238 = t72 * t184;
    let t239 = t12 * t64;
    let t240 = t238 + t239;
    let t241 = t35 * t64;
    let t242 = t240 + t241;
    let t243 = t13 * t118;
    let t244 = t114 + t243;
    let t245 = t20 * t127;
    let t246 = t244 + t245;
    let t247 = t13 * t140;
    let t248 = t139 + t247;
    let t249 = t13 * t146;
    let t250 = t248 + t249;
    let t251 = t158 * t185;
    let t252 = t75 * t118;
    let t253 = t251 + t252;
    let t254 = t75 * t127;
    let t255 = t253 + t254;
    let t256 = t166 + t247;
    let t257 = t249 + t256;
    let t258 = t175 + t243;
    let t259 = t245 + t258;
    let t260 = t13 * t19;
    let t261 = t14 + t260;
    let t262 = t20 * t32;
    let t263 = t261 + t262;
    let t264 = t36 + t263;
    let t265 = t20 * t45;
    let t266 = t44 + t265;
    let t267 = t20 * t51;
    let t268 = t266 + t267;
    let t269 = t61 + t268;
    let t270 = t71 * t185;
    let t271 = t19 * t75;
    let t272 = t270 + t271;
    let t273 = t32 * t75;
    let t274 = t272 + t273;
    let t275 = t87 + t265;
    let t276 = t267 + t275;
    let t277 = t95 + t276;
    let t278 = t97 + t260;
    let t279 = t262 + t278;
    let t280 = t105 + t279;
    let t281 = 0.0_f64;
    [
        [[t40, t37], [t62, t59], [t86, t84], [t96, t94], [t107, t106]],
        [
            [t129, t126],
            [t151, t148],
            [t163, t157],
            [t172, t170],
            [t181, t180],
        ],
        [
            [t199, t198],
            [t211, t209],
            [t232, t281],
            [t237, t209],
            [t199, t242],
        ],
        [
            [t246, t180],
            [t172, t250],
            [t255, t157],
            [t151, t257],
            [t259, t126],
        ],
        [
            [t107, t264],
            [t269, t94],
            [t86, t274],
            [t277, t59],
            [t40, t280],
        ],
    ]
}
