//! The doc examples of the per-kernel batch methods (`one_input!` and
//! `two_inputs!` in `methods.rs`): each method's example calls it on two items and
//! asserts that item i is bit for bit the scalar kernel of the same name in
//! [`crate::raw`] at item i. These macros expand to string literals (doc lines).

/// Two input items for the argument `$a` of method `$m`, as a Rust literal: a
/// generic frame and a special one (identity, pole, non-unit quaternion).
macro_rules! ex_items {
    (theta_phi, $m:ident) => {
        "[[0.7, -1.2], [0.0, 0.4]]"
    };
    (euler, $m:ident) => {
        "[[0.3, 0.7, -1.2], [-2.0, 0.0, 0.1]]"
    };
    (q, $m:ident) => {
        "[[1.0, 2.0, -0.5, 0.25], [0.0, 0.0, 0.0, -1.0]]"
    };
    (cols, $m:ident) => {
        "[[2.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0, -2.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0, -2.0 / 3.0, 2.0 / 3.0], [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]]"
    };
    (w, encode_upper) => {
        "[[0.36, 0.48, 0.8], [0.0, 0.0, 1.0]]"
    };
    (w, decode_upper) => {
        "[[0.36, 0.48, 0.8], [0.0, 0.0, 1.0]]"
    };
    (w, frame_upper) => {
        "[[0.36, 0.48, 0.8], [0.0, 0.0, 1.0]]"
    };
    (w, $m:ident) => {
        "[[0.36, 0.48, -0.8], [0.0, 0.6, -0.8]]"
    };
}

/// The scalar kernel's frame arguments from the flat item `x`.
macro_rules! ex_args {
    (theta_phi) => {
        "x[0], x[1]"
    };
    (euler) => {
        "x[0], x[1], x[2]"
    };
    (cols) => {
        "[[x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]]"
    };
    ($a:ident) => {
        "x"
    };
}

/// Two items of the second input: Stokes vectors (`s`), S2L2 vectors (`r`) or up
/// vectors (`u`).
macro_rules! ex_second {
    (s) => {
        "[[1.0, 0.3, -0.4, 0.2], [2.0, -1.0, 0.5, 0.0]]"
    };
    (r) => {
        "[[1.0, 0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7, -0.8, 0.9, 0.25, 0.2], [0.5; 12]]"
    };
    (u) => {
        "[[0.0, 0.0, 1.0], [0.3, -1.0, 2.0]]"
    };
}

/// The scalar output `want` as a flat slice, in the struct-of-arrays order.
macro_rules! ex_flat {
    (y) => {
        "want.as_flattened()"
    };
    (d) => {
        "want.as_flattened().as_flattened()"
    };
    (f) => {
        "want.as_flattened()"
    };
    ($o:ident) => {
        "&want"
    };
}

/// The opening lines of both examples of method `$m`: the imports and the inputs.
macro_rules! ex_head {
    ($t:ident, $m:ident, $a:ident, [$($b:ident)?]) => {
        concat!(
            "```\n",
            "use s2l2::batch::Batch;\n",
            "use s2l2::raw::", stringify!($t), " as raw;\n",
            "let x = ", ex_items!($a, $m), ";\n",
            $("let ", stringify!($b), " = ", ex_second!($b), ";\n",)?
        )
    };
}

/// Doc lines, in order, of the array-of-structs example of a kernel method.
macro_rules! ex_aos {
    ($t:ident, $m:ident, $a:ident, [$($b:ident)?]) => {
        concat!(
            ex_head!($t, $m, $a, [$($b)?]),
            "let mut out = [Default::default(); 2];\n",
            "Batch::<", stringify!($t), ">::new().", stringify!($m), "(&x, ",
                $("&", stringify!($b), ", ",)? "&mut out)?;\n",
            "// Item i is bit for bit the scalar kernel at item i.\n",
            "for (i, &x) in x.iter().enumerate() {\n",
            "    assert_eq!(out[i], raw::", stringify!($m), "(", ex_args!($a), $(", ", stringify!($b), "[i]",)? "));\n",
            "}\n",
            "# Ok::<(), s2l2::batch::BatchError>(())\n",
            "```"
        )
    };
}

/// Doc lines of the struct-of-arrays example of a kernel method.
macro_rules! ex_soa {
    ($t:ident, $soa:ident, $m:ident, $a:ident, $na:literal, [$($b:ident $nb:literal)?], $o:ident, $no:literal) => {
        concat!(
            ex_head!($t, $m, $a, [$($b)?]),
            "// One slice per component of the items (see the module docs).\n",
            "let xs: [Vec<", stringify!($t), ">; ", stringify!($na),
                "] = core::array::from_fn(|k| x.iter().map(|v| v[k]).collect());\n",
            $("let bs: [Vec<", stringify!($t), ">; ", stringify!($nb), "] = core::array::from_fn(|k| ",
                stringify!($b), ".iter().map(|v| v[k]).collect());\n",)?
            "let mut outs: [Vec<", stringify!($t), ">; ", stringify!($no), "] = core::array::from_fn(|_| vec![0.0; 2]);\n",
            "Batch::<", stringify!($t), ">::new().", stringify!($soa), "(\n",
            "    xs.each_ref().map(|v| &v[..]),\n",
            $("    ", stringify!(bs), ".each_ref().map(|v| &v[..]),\n", ex_nothing!($b),)?
            "    outs.each_mut().map(|v| &mut v[..]),\n",
            ")?;\n",
            "for (i, &x) in x.iter().enumerate() {\n",
            "    let want = raw::", stringify!($m), "(", ex_args!($a), $(", ", stringify!($b), "[i]",)? ");\n",
            "    let want: &[", stringify!($t), "] = ", ex_flat!($o), ";\n",
            "    assert!(want.iter().enumerate().all(|(k, w)| outs[k][i] == *w));\n",
            "}\n",
            "# Ok::<(), s2l2::batch::BatchError>(())\n",
            "```"
        )
    };
}

/// Expands to nothing (uses a repetition's variable inside `$(…)?`).
macro_rules! ex_nothing {
    ($x:tt) => {
        ""
    };
}

/// The glam vector type of a precision (a [`crate::real::Direction`]).
macro_rules! ex_vec {
    (f32) => {
        "glam::Vec3"
    };
    (f64) => {
        "glam::DVec3"
    };
}
