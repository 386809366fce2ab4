//! The names of views and styles: every one parses back from the name a command line or a file
//! name uses, and an unknown one is an error that lists the names understood.

use face_render::{FaceStyle, View};

#[test]
fn every_view_and_style_round_trips_through_its_name() {
    for v in View::ALL {
        assert_eq!(v.name().parse::<View>(), Ok(v));
        assert!(!v.description().is_empty());
    }
    for s in FaceStyle::ALL {
        assert_eq!(s.name().parse::<FaceStyle>(), Ok(s));
        assert!(!s.description().is_empty());
    }
    let err = "sideways".parse::<View>().unwrap_err();
    assert_eq!(err.expected, ["front", "profile", "chin", "three-quarter"]);
    assert!(
        err.to_string().contains("sideways") && err.to_string().contains("three-quarter"),
        "{err}"
    );
    assert!("Shaded".parse::<FaceStyle>().is_err(), "names are lower case");
}
