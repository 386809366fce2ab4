//! Property tests: random valid notations, written with the case and spacing FACS users use,
//! parse to the same set and print canonically to a fixed point.

use facs::{ActionUnit, AuScore, AuSet, Intensity, IntensityScale, Laterality, MuscleTable};
use proptest::prelude::*;

fn laterality() -> impl Strategy<Value = Laterality> {
    prop_oneof![
        3 => Just(Laterality::Both),
        1 => Just(Laterality::Left),
        1 => Just(Laterality::Right),
        1 => Just(Laterality::Unilateral),
    ]
}

fn intensity() -> impl Strategy<Value = Option<Intensity>> {
    prop_oneof![Just(None), (0usize..5).prop_map(|i| Intensity::ALL.get(i).copied())]
}

/// A valid set: random candidate scores, keeping those the set accepts.
fn valid_set() -> impl Strategy<Value = AuSet> {
    let codes: Vec<ActionUnit> = ActionUnit::all().collect();
    let n = codes.len();
    proptest::collection::vec((0..n, laterality(), intensity()), 0..12).prop_map(move |candidates| {
        let mut set = AuSet::new();
        for (i, lat, level) in candidates {
            let Some(&au) = codes.get(i) else { continue };
            let lat = if au.info().unilateral { lat } else { Laterality::Both };
            let score = AuScore {
                au,
                laterality: lat,
                intensity: level,
            };
            let _ = set.try_insert(score);
        }
        set
    })
}

/// The set written by a person: any order, optional `AU`, mixed case, spaces around `+`.
fn written(set: &AuSet, order: &[usize], lower: &[bool], spaces: &[u8], au_prefix: &[bool]) -> String {
    let scores = set.scores();
    let mut parts = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        let Some(s) = scores.get(i % scores.len().max(1)) else {
            continue;
        };
        let mut text = format!(
            "{}{}{}",
            s.laterality.prefix(),
            if au_prefix.get(k).copied().unwrap_or(false) {
                "AU"
            } else {
                ""
            },
            s.au.number()
        );
        if let Some(l) = s.intensity {
            text.push(l.letter());
        }
        if lower.get(k).copied().unwrap_or(false) {
            text = text.to_lowercase();
        }
        parts.push(text);
    }
    let mut out = String::new();
    for (k, p) in parts.iter().enumerate() {
        if k > 0 {
            let pad = " ".repeat(usize::from(spaces.get(k).copied().unwrap_or(0) % 3));
            out.push_str(&pad);
            out.push('+');
            out.push_str(&pad);
        }
        out.push_str(p);
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn canonical_print_parses_back_to_the_same_set(set in valid_set()) {
        prop_assume!(!set.is_empty());
        let text = set.to_string();
        let back = AuSet::parse(&text).expect("canonical text parses");
        prop_assert_eq!(&back, &set);
        prop_assert_eq!(back.to_string(), text);
    }

    #[test]
    fn hand_written_variants_parse_to_the_same_set(
        set in valid_set(),
        seed in proptest::collection::vec(any::<usize>(), 12),
        lower in proptest::collection::vec(any::<bool>(), 12),
        spaces in proptest::collection::vec(any::<u8>(), 12),
        au_prefix in proptest::collection::vec(any::<bool>(), 12),
    ) {
        prop_assume!(!set.is_empty());
        // A permutation of the scores from the seed.
        let mut order: Vec<usize> = (0..set.len()).collect();
        for i in (1..order.len()).rev() {
            let j = seed.get(i).copied().unwrap_or(0) % (i + 1);
            order.swap(i, j);
        }
        let text = format!("  {}  ", written(&set, &order, &lower, &spaces, &au_prefix));
        let back = AuSet::parse(&text).expect("hand-written text parses");
        prop_assert_eq!(back, set);
    }

    #[test]
    fn status_of_any_valid_set_is_within_unit_range(set in valid_set()) {
        let (muscles, rigid) = set.to_status(&MuscleTable::default(), &IntensityScale::default());
        for (_, v) in muscles.iter() {
            prop_assert!((0.0..=1.0).contains(&v));
        }
        for (_, v) in rigid.fields() {
            prop_assert!((-1.0..=1.0).contains(&v));
        }
    }
}
