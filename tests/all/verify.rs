//! `verify`: hand linearizations against the exact one. The chapter's own
//! printed matrices, shipped as hand files, must reproduce the errata table
//! (docs/errata.md) entry by entry, each with the condition the table gives.

use flightlin::io::verify::*;

fn hand(name: &str) -> HandModel {
    load_hand(&format!("{}/hand/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn found(ms: &[Mismatch]) -> Vec<(String, usize, usize, Vec<String>)> {
    let mut v: Vec<_> = ms
        .iter()
        .map(|m| (m.matrix.clone(), m.row, m.col, m.conditions.clone()))
        .collect();
    v.sort();
    v
}

#[test]
fn chapter_longitudinal_reproduces_errata_e1_and_e6() {
    let ms = verify(&hand("chapter_longitudinal.toml"), 20, 1).unwrap();
    let ms: Vec<Mismatch> = ms
        .into_iter()
        .filter(|m| m.matrix != "A" && m.matrix != "B")
        .collect();
    let w0 = "when W0 != 0".to_string();
    let ud = "when the udot derivatives are non-zero".to_string();
    assert_eq!(
        found(&ms),
        vec![
            ("K".into(), 1, 2, vec![w0]),         // E1
            ("M".into(), 0, 0, vec![ud.clone()]), // E6
            ("M".into(), 1, 0, vec![ud.clone()]),
            ("M".into(), 2, 0, vec![ud]),
        ]
    );
}

#[test]
fn chapter_lateral_reproduces_errata_e2_to_e5() {
    let ms = verify(&hand("chapter_lateral.toml"), 20, 2).unwrap();
    let q0bc = "when q0 != 0 and b != c".to_string();
    assert_eq!(
        found(&ms),
        vec![
            ("K".into(), 0, 2, vec!["when W0 != 0".to_string()]), // E2
            ("K".into(), 1, 2, vec![q0bc.clone()]),               // E3
            ("K".into(), 2, 1, vec![q0bc]),                       // E4
            ("K".into(), 4, 3, vec!["when q0 != 0".to_string()]), // E5
        ]
    );
}

#[test]
fn corrected_hand_file_verifies_clean() {
    let text = std::fs::read_to_string(format!(
        "{}/hand/chapter_lateral.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let fixed = text
        .replace("\"-b1*CY_r + m1\"", "\"-b1*CY_r + m1*U0/Vref\"")
        .replace("q0*(Jz1 - Jy1)", "q0*(Jz - Jy)/(0.5*rho*Vref^2*S*b)")
        .replace("q0*(Jy1 - Jx1)", "q0*(Jy - Jx)/(0.5*rho*Vref^2*S*b)")
        + "\n\"K[4][3]\" = \"-q0\"\n";
    let h = parse_hand("fixed.toml", &fixed).unwrap();
    assert!(verify(&h, 20, 3).unwrap().is_empty());
}

#[test]
fn a_sign_error_is_found_under_the_chapters_own_assumptions() {
    let text = std::fs::read_to_string(format!(
        "{}/hand/chapter_longitudinal.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let wrong = text.replace("\"-Cm_alpha\"", "\"Cm_alpha\"");
    let h = parse_hand("wrong.toml", &wrong).unwrap();
    let ms = verify(&h, 10, 4).unwrap();
    let k = ms
        .iter()
        .find(|m| m.matrix == "K" && m.row == 2 && m.col == 1)
        .unwrap();
    assert!(k.conditions.iter().any(|c| c.starts_with("even under")));
    assert_eq!(k.user_value, -k.exact_value);
}

#[test]
fn unknown_symbol_is_an_error_naming_it() {
    let e = parse_hand(
        "h.toml",
        "form = \"longitudinal\"\n\"K[0][0]\" = \"-CX_uu\"\n",
    )
    .unwrap_err();
    let s = e.to_string();
    assert!(
        s.contains("h.toml") && s.contains("CX_uu") && s.contains("did you mean `CX_u`"),
        "{s}"
    );
    let e = parse_hand("h.toml", "form = \"lateral\"\nM = [[1, 2]]\n").unwrap_err();
    assert!(e.to_string().contains("expected 5 rows"), "{e}");
}
