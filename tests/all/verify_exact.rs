//! `verify` decides exactly (issue 17, item 7; item 11 for the names): each
//! hand entry in the normal form of the symbolic derivation, against the
//! derived formulas and the symbolic `A`, `B`, with the random-point check
//! beside it. The expected outcomes come from the chapter and
//! docs/errata.md, and from algebra written out in the comments, never
//! from the code under test; the random-point check (dual numbers) confirms
//! each of them independently.

use flightlin::io::verify::exact::{verify_exact, Decision, EntryCheck, ExactReport};
use flightlin::io::verify::parse_hand;
use flightlin::Error;

const LON: &str = include_str!("../../hand/chapter_longitudinal.toml");
const LAT: &str = include_str!("../../hand/chapter_lateral.toml");

/// The chapter's longitudinal form with E1 and E6 corrected (docs/errata.md):
/// exact at every reference of (2.92).
fn corrected_lon() -> String {
    LON.replace("\"-c1*CZ_q - m1\"", "\"-c1*CZ_q - m1*U0/Vref\"")
        + "\"M[0][0]\" = \"m1 - c1*CX_udot\"\n\"M[1][0]\" = \"-c1*CZ_udot\"\n\"M[2][0]\" = \"-c1*Cm_udot\"\n"
}

/// The corrected longitudinal form with `K[Z][q]` written as `e`.
fn with_kzq(e: &str) -> String {
    corrected_lon() + &format!("\"K[1][2]\" = \"{e}\"\n")
}

fn check(text: &str, seed: u64) -> ExactReport {
    verify_exact(&parse_hand("test.toml", text).unwrap(), 8, seed).unwrap()
}

fn entry<'a>(r: &'a ExactReport, m: &str, i: usize, j: usize) -> &'a EntryCheck {
    r.entries
        .iter()
        .find(|e| e.matrix == m && e.row == i && e.col == j)
        .unwrap()
}

fn conditions(e: &EntryCheck) -> Vec<String> {
    e.random
        .as_ref()
        .map(|m| m.conditions.clone())
        .unwrap_or_default()
}

#[test]
fn the_same_formula_written_differently_is_decided_equal() {
    // K_LON[Z][q] = -c1*CZ_q - m1*U0/Vref (docs/errata.md, E1), rewritten:
    let cases = [
        // signs and parentheses moved
        "-(c1*CZ_q) - m1*U0/Vref",
        // over a common denominator
        "(-c1*CZ_q*Vref - m1*U0)/Vref",
        // base symbols: c1 = c/(2 Vref), m1 = m/(1/2 rho Vref S), so
        // m1 U0/Vref = 2 m U0/(rho Vref^2 S)
        "-c*CZ_q/(2*Vref) - 2*m*U0/(rho*Vref^2*S)",
        // Vref = |v0| = sqrt(U0^2 + W0^2) at (2.92): the relation Vref^2 =
        // U0^2 + W0^2 alone does not give it (sqrt(..) = -Vref satisfies it
        // too), the signs do: a square root is not negative, Vref > 0
        "-c1*CZ_q - m1*U0/sqrt(U0^2 + W0^2)",
        // 1/Vref = Vref/Vref^2 = Vref/(U0^2 + W0^2)
        "-c1*CZ_q - m1*U0*Vref/(U0^2 + W0^2)",
        // sin^2 + cos^2 = 1, tan = sin/cos
        "-c1*CZ_q - m1*U0/Vref*(sin(theta0)^2 + cos(theta0)^2)",
        "-c1*CZ_q - m1*U0/Vref*tan(theta0)*cos(theta0)/sin(theta0)",
        // derivatives off the chessboard (2.88) are zero in the chapter's model
        "-c1*CZ_q - m1*U0/Vref + CX_beta + 3*Cl_alpha*q0",
        // exact decimals: 0.1 is 1/10, 2.5e-1 is 1/4
        "-0.1*10*c1*CZ_q - 2.5e-1*4*m1*U0/Vref",
        // ^ binds tighter than a unary minus: q0^2 + -q0^2 = 0 (exmex alone
        // would read (-q0)^2 and the random points would see 2 q0^2)
        "-c1*CZ_q - m1*U0/Vref + q0^2 + -q0^2",
    ];
    for (k, text) in cases.iter().enumerate() {
        let r = check(&with_kzq(text), 10 + k as u64);
        let e = entry(&r, "K", 1, 2);
        assert_eq!(e.decision, Decision::Equal, "{text}: {e:?}");
        assert!(e.random.is_none() && e.note.is_none(), "{text}: {e:?}");
        assert!(r.differing().is_empty(), "{text}:\n{}", r.text());
        assert!(r.entries.iter().all(|e| e.decided()), "{text}");
        assert_eq!(r.entries.len(), 4 * 4 * 2 + 4 * 2);
    }
    // sin is odd and cos even: K_LON[X][theta] = m1 g cos(theta0)/Vref,
    // K_LON[Z][theta] = m1 g sin(theta0)/Vref (2.104b)
    let text = corrected_lon()
        + "\"K[0][3]\" = \"m1*g*cos(-theta0)/Vref\"\n\"K[1][3]\" = \"-m1*g*sin(-theta0)/Vref\"\n";
    let r = check(&text, 30);
    for j in [0, 1] {
        assert_eq!(entry(&r, "K", j, 3).decision, Decision::Equal);
    }
    assert!(r.differing().is_empty(), "{}", r.text());
}

#[test]
fn the_printed_entry_is_not_equal_and_the_exact_formula_is_shown() {
    let r = check(&with_kzq("-c1*CZ_q - m1"), 1);
    let e = entry(&r, "K", 1, 2);
    assert_eq!(e.decision, Decision::NotEqual);
    assert_eq!(e.name(r.form), "K_LON[Z][q]");
    assert_eq!(e.exact, "-c1*CZ_q - m1*U0/Vref");
    // printed - exact = -m1 + m1 U0/Vref = m1 (U0 - Vref)/Vref
    assert_eq!(e.difference.as_deref(), Some("m1*(U0 - Vref)/Vref"));
    assert!(e.chapter_printed);
    // the random points see it exactly where U0 != Vref
    assert_eq!(conditions(e), vec!["when W0 != 0".to_string()]);
    assert_eq!(r.differing().len(), 1);
    let text = r.text();
    for line in [
        "  K_LON[Z][q] = K[1][2] (Z row, q column) = \"-c1*CZ_q - m1\": not equal, decided exactly  [E1]",
        "    exact:         -c1*CZ_q - m1*U0/Vref",
        "    yours - exact: m1*(U0 - Vref)/Vref",
    ] {
        assert!(text.lines().any(|l| l == line), "{line:?} missing:\n{text}");
    }
    // a wrong entry that is not the printed one is not an erratum of the book
    let r = check(&with_kzq("-c1*CZ_q - 2*m1*U0/Vref"), 2);
    let e = entry(&r, "K", 1, 2);
    assert_eq!(e.decision, Decision::NotEqual);
    assert!(!e.chapter_printed);
    assert_eq!(e.difference.as_deref(), Some("-m1*U0/Vref"));
    assert!(!r.text().contains("[E1]"), "{}", r.text());
}

/// The entries where the printed forms differ, by docs/errata.md.
const LON_ERRATA: [(&str, usize, usize); 4] = [("K", 1, 2), ("M", 0, 0), ("M", 1, 0), ("M", 2, 0)];
const LAT_ERRATA: [(&str, usize, usize); 4] = [("K", 0, 2), ("K", 1, 2), ("K", 2, 1), ("K", 4, 3)];

#[test]
fn the_chapters_forms_are_decided_entry_by_entry_at_the_errata() {
    for (text, errata, seed) in [(LON, &LON_ERRATA, 3), (LAT, &LAT_ERRATA, 4)] {
        let r = check(text, seed);
        for e in &r.entries {
            let erratum = errata.contains(&(e.matrix.as_str(), e.row, e.col));
            let want = if erratum {
                Decision::NotEqual
            } else {
                Decision::Equal
            };
            assert_eq!(e.decision, want, "{}", e.name(r.form));
            assert!(e.chapter_printed, "{}", e.name(r.form));
            assert_eq!(e.random.is_some(), erratum, "{}", e.name(r.form));
        }
    }
    // the exact formulas of docs/errata.md, as written there, are decided
    // equal: E2 to E5 with qbar = 1/2 rho Vref^2
    let corrected = LAT
        .replace("\"-b1*CY_r + m1\"", "\"-b1*CY_r + m1*U0/Vref\"")
        .replace(
            "\"-b1*Cl_r + q0*(Jz1 - Jy1)\"",
            "\"-b1*Cl_r + q0*(Jz - Jy)/(1/2*rho*Vref^2*S*b)\"",
        )
        .replace(
            "\"-b1*Cn_p + q0*(Jy1 - Jx1)\"",
            "\"-b1*Cn_p + q0*(Jy - Jx)/(1/2*rho*Vref^2*S*b)\"",
        )
        + "\"K[4][3]\" = \"-q0\"\n";
    let r = check(&corrected, 5);
    assert!(r.differing().is_empty(), "{}", r.text());
    assert!(r.entries.iter().all(|e| e.decision == Decision::Equal));
    assert_eq!(r.entries.len(), 5 * 5 * 2 + 5 * 2);
    let r = check(&corrected_lon(), 6);
    assert!(r.entries.iter().all(|e| e.decision == Decision::Equal));
}

#[test]
fn an_unknown_name_is_named_with_the_valid_names() {
    for (text, name, near) in [
        ("-c1*CZ_q - m1*Xq", "Xq", None),
        ("-c1*CZ_qq - m1*U0/Vref", "CZ_qq", Some("CZ_q")),
        ("-c1*CZ_q - m1*U0/Vre", "Vre", Some("Vref")),
    ] {
        let e = parse_hand("h.toml", &with_kzq(text)).unwrap_err();
        let Error::File { path, reason } = &e else {
            panic!("expected Error::File, got {e:?}");
        };
        assert_eq!(path, "h.toml");
        assert!(reason.contains("`K[1][2]`"), "{reason}");
        assert!(
            reason.contains(&format!("unknown symbol `{name}`")),
            "{reason}"
        );
        if let Some(n) = near {
            assert!(reason.contains(&format!("did you mean `{n}`?")), "{reason}");
        }
        // the valid names: groups, reference, parameters, derivative names
        for w in [
            "valid names:",
            "m1, c1, b1, Jx1, Jy1, Jz1, Jxz1",
            "Vref, U0, W0, q0, theta0, g",
            "m, rho, S, b, c, Jx, Jy, Jz, Jxz",
            "CX, CY, CZ, Cl, Cm, Cn",
            "u, beta, alpha, p, q, r, udot, betadot, alphadot, dT, de, da, dr",
        ] {
            assert!(reason.contains(w), "{w:?} missing: {reason}");
        }
    }
    // an unknown function, and a function used as a name
    let e = parse_hand("h.toml", &with_kzq("-c1*CZ_q - m1*U0/Vref*sinn(theta0)")).unwrap_err();
    let s = e.to_string();
    assert!(
        s.contains("unknown function `sinn`") && s.contains("did you mean `sin`?"),
        "{s}"
    );
    let e = parse_hand("h.toml", &with_kzq("-c1*CZ_q - m1*cos")).unwrap_err();
    assert!(e.to_string().contains("`cos` is a function"), "{e}");
}

#[test]
fn a_function_outside_the_normal_form_falls_back_with_a_note() {
    // exp(0) = 1: right, but exp is not in the normal form
    let r = check(&with_kzq("exp(0)*(-c1*CZ_q) - m1*U0/Vref"), 7);
    let e = entry(&r, "K", 1, 2);
    assert!(
        matches!(&e.decision, Decision::RandomOnly(w) if w.contains("`exp`")),
        "{e:?}"
    );
    assert!(e.random.is_none() && !e.differs());
    assert!(e.yours.is_none());
    let note = e.note.as_deref().unwrap();
    assert!(note.contains("checked at random points only"), "{note}");
    assert!(r.differing().is_empty());
    assert!(r.text().contains("note: K_LON[Z][q]"), "{}", r.text());
    assert_eq!(r.entries.iter().filter(|e| e.decided()).count(), 39);
    // exp(q0) = 1 only where q0 = 0: the random points find it, under q0 != 0
    let r = check(&with_kzq("exp(q0)*(-c1*CZ_q) - m1*U0/Vref"), 8);
    let e = entry(&r, "K", 1, 2);
    assert!(matches!(e.decision, Decision::RandomOnly(_)));
    assert_eq!(conditions(e), vec!["when q0 != 0".to_string()]);
    assert!(e.differs());
    // a power that is neither integer nor half-integer, and abs
    for (text, what) in [
        ("-c1*CZ_q - m1*(U0/Vref)^(1/3)", "^(1/3)"),
        ("-c1*CZ_q - m1*abs(U0)/Vref", "`abs`"),
    ] {
        let r = check(&with_kzq(text), 9);
        let e = entry(&r, "K", 1, 2);
        assert!(
            matches!(&e.decision, Decision::RandomOnly(w) if w.contains(what)),
            "{e:?}"
        );
    }
}

#[test]
fn what_the_normal_form_cannot_decide_is_said_so() {
    // sin(2 theta0) = 2 sin(theta0) cos(theta0), but sin(2*theta0) is an
    // atom of its own for the normal form
    let r = check(
        &with_kzq("-c1*CZ_q - m1*U0/Vref*sin(2*theta0)/(2*sin(theta0)*cos(theta0))"),
        11,
    );
    let e = entry(&r, "K", 1, 2);
    assert!(
        matches!(&e.decision, Decision::Undecided(w) if w.contains("`sin(2*theta0)`")),
        "{e:?}"
    );
    assert!(e.random.is_none() && !e.differs());
    assert!(r.text().contains("not decided exactly"), "{}", r.text());
    // sqrt(U0^2) = |U0|: U0 > 0 at every random point, but the sign of U0 is
    // not known (only Vref and the parameters are positive by definition)
    let r = check(&with_kzq("-c1*CZ_q - m1*sqrt(U0^2)/Vref"), 12);
    let e = entry(&r, "K", 1, 2);
    assert!(
        matches!(&e.decision, Decision::Undecided(w) if w.contains("sqrt(U0^2)")),
        "{e:?}"
    );
    assert!(e.random.is_none());
    // undecided and wrong: sqrt(U0^2 + q0^2) is U0 (> 0 at every random
    // point) only where q0 = 0; the random points find it under q0 != 0
    let r = check(&with_kzq("-c1*CZ_q - m1*sqrt(U0^2 + q0^2)/Vref"), 13);
    let e = entry(&r, "K", 1, 2);
    assert!(matches!(e.decision, Decision::Undecided(_)), "{e:?}");
    assert!(e.differs());
    assert_eq!(conditions(e), vec!["when q0 != 0".to_string()]);
}

#[test]
fn a_difference_the_random_points_cannot_see_is_still_found() {
    // the classes of random points switch on one departure from the
    // chapter's assumptions at a time, so W0 q0 is zero at every one of them
    let r = check(&with_kzq("-c1*CZ_q - m1*U0/Vref + W0*q0"), 14);
    let e = entry(&r, "K", 1, 2);
    assert_eq!(e.decision, Decision::NotEqual);
    assert_eq!(e.difference.as_deref(), Some("W0*q0"));
    assert!(e.random.is_none() && e.differs());
    assert!(
        e.note.as_deref().unwrap().contains("do not separate"),
        "{e:?}"
    );
    // equal as formulas, but 0/0 at W0 = 0 as written
    let r = check(&with_kzq("-c1*CZ_q - m1*U0/Vref + W0/W0 - 1"), 15);
    let e = entry(&r, "K", 1, 2);
    assert_eq!(e.decision, Decision::Equal);
    assert!(
        e.differs() && e.note.as_deref().unwrap().contains("not finite"),
        "{e:?}"
    );
}

/// `A = -M^-1 K`, `B = M^-1 U` of the longitudinal form with the `udot`
/// derivatives zero, derived by hand from (2.104) corrected (E1): with `D =
/// m1 - c1 CZ_alphadot`, the Z row gives `alpha' = (-K_Z x + U_Z u)/D`, the
/// X row `u' = (-K_X x + U_X u + c1 CX_alphadot alpha')/m1`, the M row `q'
/// = (-K_M x + U_M u + c1 Cm_alphadot alpha')/Jy1`, and `theta' = q`.
/// (Checked once against `flightlin linearize --format json` at a
/// reference with alpha = 0.1, theta = 0.2, q = 0.05 and non-zero
/// `CZ_alphadot`, `CX_alphadot`: A[M][alpha], A[M][q], A[Z][u],
/// A[X][theta], A[Z][theta], B[M][de], B[Z][de] agree to 4e-16.)
const AB_NO_UDOT: &str = r#"
form = "longitudinal"
A = [
  ["CX_u/m1 + c1*CX_alphadot*(CZ_u + m1*q0)/(m1*(m1 - c1*CZ_alphadot))",
   "(CX_alpha - m1*q0)/m1 + c1*CX_alphadot*CZ_alpha/(m1*(m1 - c1*CZ_alphadot))",
   "(c1*CX_q - m1*W0/Vref)/m1 + c1*CX_alphadot*(c1*CZ_q + m1*U0/Vref)/(m1*(m1 - c1*CZ_alphadot))",
   "-g*cos(theta0)/Vref - c1*CX_alphadot*g*sin(theta0)/(Vref*(m1 - c1*CZ_alphadot))"],
  ["(CZ_u + m1*q0)/(m1 - c1*CZ_alphadot)",
   "CZ_alpha/(m1 - c1*CZ_alphadot)",
   "(c1*CZ_q + m1*U0/Vref)/(m1 - c1*CZ_alphadot)",
   "-m1*g*sin(theta0)/(Vref*(m1 - c1*CZ_alphadot))"],
  ["Cm_u/Jy1 + c1*Cm_alphadot*(CZ_u + m1*q0)/(Jy1*(m1 - c1*CZ_alphadot))",
   "Cm_alpha/Jy1 + c1*Cm_alphadot*CZ_alpha/(Jy1*(m1 - c1*CZ_alphadot))",
   "c1*Cm_q/Jy1 + c1*Cm_alphadot*(c1*CZ_q + m1*U0/Vref)/(Jy1*(m1 - c1*CZ_alphadot))",
   "-c1*Cm_alphadot*m1*g*sin(theta0)/(Vref*Jy1*(m1 - c1*CZ_alphadot))"],
  ["0", "0", "1", "0"],
]
B = [
  ["CX_dT/m1 + c1*CX_alphadot*CZ_dT/(m1*(m1 - c1*CZ_alphadot))",
   "CX_de/m1 + c1*CX_alphadot*CZ_de/(m1*(m1 - c1*CZ_alphadot))"],
  ["CZ_dT/(m1 - c1*CZ_alphadot)", "CZ_de/(m1 - c1*CZ_alphadot)"],
  ["Cm_dT/Jy1 + c1*Cm_alphadot*CZ_dT/(Jy1*(m1 - c1*CZ_alphadot))",
   "Cm_de/Jy1 + c1*Cm_alphadot*CZ_de/(Jy1*(m1 - c1*CZ_alphadot))"],
  ["0", "0"],
]
"#;

#[test]
fn a_hand_state_space_is_decided_against_the_symbolic_a_and_b() {
    let r = check(AB_NO_UDOT, 16);
    assert_eq!(r.entries.len(), 4 * 4 + 4 * 2);
    let udot = vec!["when the udot derivatives are non-zero".to_string()];
    for e in &r.entries {
        assert!(e.decided(), "{}", e.name(r.form));
        if e.row < 3 {
            // with udot derivatives det M has the terms c1 CX_udot, c1^2
            // CX_alphadot CZ_udot, ... that the hand A, B lack: not equal
            // exactly, and the random points agree only without them
            assert_eq!(e.decision, Decision::NotEqual, "{}", e.name(r.form));
            assert_eq!(conditions(e), udot, "{}", e.name(r.form));
        } else {
            assert_eq!(e.decision, Decision::Equal, "{}", e.name(r.form));
            assert!(e.random.is_none());
        }
    }
    // kin_q: theta' = q
    assert_eq!(entry(&r, "A", 3, 2).exact, "1");
    // the exact A[Z][alpha] has the udot terms over the full determinant
    let a11 = &entry(&r, "A", 1, 1).exact;
    assert!(a11.contains("CZ_udot") && a11.contains("CX_udot"), "{a11}");
    // a slip in the hand A (D left out) is found even under the chapter's
    // assumptions, where CZ_alphadot is still non-zero
    let wrong = AB_NO_UDOT.replace("\"CZ_alpha/(m1 - c1*CZ_alphadot)\"", "\"CZ_alpha/m1\"");
    let r = check(&wrong, 17);
    let e = entry(&r, "A", 1, 1);
    assert_eq!(e.decision, Decision::NotEqual);
    assert!(
        conditions(e).iter().any(|c| c.starts_with("even under")),
        "{e:?}"
    );
    // B alone, and a correct A entry written differently
    let r = check(
        "form = \"longitudinal\"\n\"A[3][2]\" = \"2 - 1\"\n\"A[3][0]\" = 0\n\"A[3][1]\" = \"0*m1\"\n\"A[3][3]\" = \"q0 - q0\"\n\"A[0][0]\" = \"1\"\nA = [[\"0\",\"0\",\"0\",\"0\"],[\"0\",\"0\",\"0\",\"0\"],[\"0\",\"0\",\"0\",\"0\"],[\"0\",\"0\",\"0\",\"0\"]]\n",
        18,
    );
    assert_eq!(entry(&r, "A", 3, 2).decision, Decision::Equal);
    assert_eq!(entry(&r, "A", 3, 3).decision, Decision::Equal);
    assert_eq!(entry(&r, "A", 0, 0).decision, Decision::NotEqual);
}

#[test]
fn the_command_line_prints_the_exact_formula_of_a_wrong_entry() {
    let dir = std::env::temp_dir().join(format!("flightlin-verify-exact-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |text: &str, name: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_flightlin"))
            .args(["verify", "--hand", p.to_str().unwrap()])
            .output()
            .unwrap();
        (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stdout).into_owned(),
        )
    };
    let (code, out) = run(&with_kzq("-c1*CZ_q - m1"), "wrong.toml");
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains(
            "1 entry differs from the exact linearization (40 of 40 entries decided exactly"
        ),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l == "    exact:         -c1*CZ_q - m1*U0/Vref"),
        "{out}"
    );
    let (code, out) = run(
        &with_kzq("-c1*CZ_q - m1*U0/sqrt(U0^2 + W0^2)"),
        "right.toml",
    );
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("0 entries differ"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}
