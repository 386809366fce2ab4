//! The tracker, the 68 iBUG landmarks and the regions on a real photograph: NASA's astronaut
//! portrait (public domain; `tools/fetch_test_images.py`), placed in frames of other sizes.

use vision::{FaceCrop, FaceModels, FaceRegion, Neutral, Tracker, VisionError};

/// The portrait scaled to `side`, pasted at (`x`, `y`) into a mid-grey `w` x `h` frame.
fn framed(side: u32, x: u32, y: u32, w: u32, h: u32) -> Vec<u8> {
    let path = format!("{}/tests/data/astronaut.png", env!("CARGO_MANIFEST_DIR"));
    let img = image::open(&path).unwrap_or_else(|e| panic!("{path}: {e}")).to_rgb8();
    let small = image::imageops::resize(&img, side, side, image::imageops::FilterType::Triangle);
    let mut frame = image::RgbImage::from_pixel(w, h, image::Rgb([128, 128, 128]));
    image::imageops::overlay(&mut frame, &small, i64::from(x), i64::from(y));
    frame.into_raw()
}

/// Hand marks on the 512 x 512 portrait (pixels): the subject's right eye's outer and inner
/// corners, the left eye's inner and outer, the right and left mouth corners.
const EYE_AND_MOUTH_CORNERS: [[f32; 2]; 6] = [
    [195.0, 101.0],
    [214.0, 104.0],
    [237.0, 105.0],
    [257.0, 104.0],
    [202.0, 139.0],
    [246.0, 143.0],
];

fn dist(a: [f32; 2], b: [f32; 2]) -> f32 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

#[test]
fn a_face_in_a_wide_frame_is_found_where_it_is() {
    let models = FaceModels::load().expect("models");
    // 400 px of portrait at (150, 50) in a 640 x 480 frame: the detector reads it letterboxed.
    let (s, ox, oy) = (400.0 / 512.0, 150.0, 50.0);
    let rgb = framed(400, 150, 50, 640, 480);
    let faces = models.find_faces(&rgb, 640, 480, 0.5).expect("runs");
    assert_eq!(faces.len(), 1, "{faces:?}");
    let by_hand = [[203.0, 101.0], [247.0, 108.0], [222.0, 125.0], [219.0, 146.0]];
    for (k, p) in by_hand.iter().enumerate() {
        let want = [ox + s * p[0], oy + s * p[1]];
        let got = [faces[0].keypoints[k][0] * 640.0, faces[0].keypoints[k][1] * 480.0];
        // The frame is 640 px square to the detector's 128: 15 px here are 3 of its own, which
        // is as close as its keypoints come (the face mesh below is within 6 px).
        assert!(dist(got, want) < 15.0, "keypoint {k} at {got:?}, want {want:?}");
    }
}

#[test]
fn the_tracker_follows_a_moving_face_from_frame_to_frame() {
    let mut tracker = Tracker::new(FaceModels::load().expect("models"));
    let s = 400.0 / 512.0;
    for (i, dx) in [0u32, 8, 16, 24].into_iter().enumerate() {
        let rgb = framed(400, 100 + dx, 40, 640, 480);
        let face = tracker.track(&rgb, 640, 480).expect("runs").expect("a face");
        assert_eq!(face.detected, i == 0, "frame {i}: detected only in the first");
        assert!(face.presence > 0.9, "frame {i}: presence {}", face.presence);
        let lm = vision::ibug68(&face.points).expect("68");
        for (k, mark) in [36, 39, 42, 45, 48, 54].into_iter().zip(EYE_AND_MOUTH_CORNERS) {
            let want = [(100 + dx) as f32 + s * mark[0], 40.0 + s * mark[1]];
            assert!(
                dist(lm[k], want) < 6.0,
                "frame {i}, iBUG {k} at {:?}, want {want:?}",
                lm[k]
            );
        }
    }
    // A frame without a face: none, and the next face is looked for by the detector again.
    assert!(
        tracker
            .track(&vec![128u8; 640 * 480 * 3], 640, 480)
            .expect("runs")
            .is_none()
    );
    let again = tracker
        .track(&framed(400, 100, 40, 640, 480), 640, 480)
        .expect("runs")
        .expect("face");
    assert!(again.detected);
}

#[test]
fn the_68_landmarks_lie_in_order_on_the_face() {
    let rgb = framed(512, 0, 0, 512, 512);
    let mut tracker = Tracker::new(FaceModels::load().expect("models"));
    let face = tracker.track(&rgb, 512, 512).expect("runs").expect("a face");
    let lm = vision::ibug68(&face.points).expect("68");
    // The jaw line runs from the subject's right (image left) down round the chin and up to
    // the left.
    for k in 0..8 {
        assert!(
            lm[k][1] < lm[k + 1][1] && lm[16 - k][1] < lm[15 - k][1],
            "jaw {k} out of order"
        );
        assert!(
            lm[k][0] < lm[8][0] && lm[16 - k][0] > lm[8][0],
            "jaw {k} on the wrong side"
        );
    }
    let y = |ks: std::ops::Range<usize>| ks.clone().map(|k| lm[k][1]).sum::<f32>() / ks.len() as f32;
    let (brows, eyes, nose_tip, mouth, chin) = (y(17..27), y(36..48), lm[30][1], y(48..68), lm[8][1]);
    assert!(
        brows < eyes && eyes < nose_tip && nose_tip < mouth && mouth < chin,
        "{brows} {eyes} {nose_tip} {mouth} {chin}"
    );
    for (k, mark) in [36, 39, 42, 45, 48, 54].into_iter().zip(EYE_AND_MOUTH_CORNERS) {
        assert!(dist(lm[k], mark) < 6.0, "iBUG {k} at {:?}, by hand {mark:?}", lm[k]);
    }
    // The regions put the lips' middle, the lids and the brows where they are.
    let n = Neutral::new(&face.points).expect("a neutral");
    let r = n.regions();
    for (i, want) in [
        (0, FaceRegion::Lips),
        (17, FaceRegion::Lips),
        (159, FaceRegion::Lids),
        (386, FaceRegion::Lids),
        (105, FaceRegion::Brows),
        (334, FaceRegion::Brows),
        (4, FaceRegion::Nose),
        (152, FaceRegion::Chin),
        (10, FaceRegion::Forehead),
    ] {
        assert_eq!(r[i], want, "landmark {i}");
    }
    // Against itself, a frame has no motion.
    let f = n.features(&face.points).expect("registers");
    assert!(f.motion.iter().all(|d| d.iter().all(|v| v.abs() < 1e-4)));
}

#[test]
fn settled_landmarks_hardly_hang_on_the_crop_they_started_from() {
    let rgb = framed(512, 0, 0, 512, 512);
    let models = FaceModels::load().expect("models");
    let mut tracker = Tracker::new(models.clone());
    tracker.settle = 3;
    let base = tracker.track(&rgb, 512, 512).expect("runs").expect("a face");
    let eye = dist(
        [base.points[33][0], base.points[33][1]],
        [base.points[263][0], base.points[263][1]],
    );
    let crop = FaceCrop::from_landmarks(&base.points).expect("crop");
    let mut worst_raw = 0.0f32;
    let mut worst = 0.0f32;
    for start in [
        FaceCrop {
            side: crop.side * 1.1,
            ..crop
        },
        FaceCrop {
            side: crop.side * 0.92,
            ..crop
        },
        FaceCrop {
            centre: [crop.centre[0] + 0.03 * crop.side, crop.centre[1]],
            ..crop
        },
    ] {
        let (raw, _) = models.landmarks(&rgb, 512, 512, &start).expect("runs");
        tracker.follow_from(start);
        let settled = tracker.track(&rgb, 512, 512).expect("runs").expect("a face");
        let mean = |p: &[[f32; 3]]| {
            p.iter()
                .zip(&base.points)
                .map(|(a, b)| dist([a[0], a[1]], [b[0], b[1]]))
                .sum::<f32>()
                / p.len() as f32
        };
        worst_raw = worst_raw.max(mean(&raw) / eye);
        worst = worst.max(mean(&settled.points) / eye);
    }
    assert!(
        worst < 0.5 * worst_raw,
        "settling: {worst:.4} eye widths from {worst_raw:.4}"
    );
    assert!(
        worst < 0.01,
        "settled landmarks within 1 % of the eye width: {worst:.4}"
    );
}

#[test]
fn bad_frames_are_typed_errors() {
    let mut tracker = Tracker::new(FaceModels::load().expect("models"));
    assert!(matches!(
        tracker.track(&[0u8; 10], 4, 4),
        Err(VisionError::ImageSize { got: 10, .. })
    ));
    assert!(matches!(tracker.track(&[], 0, 0), Err(VisionError::ImageSize { .. })));
    let crop = FaceCrop {
        centre: [f32::NAN, 0.0],
        side: 10.0,
        angle: 0.0,
    };
    assert!(matches!(
        crop.sample(&[0u8; 48], 4, 4),
        Err(VisionError::BadCrop { .. })
    ));
}
