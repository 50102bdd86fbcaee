//! The request's rules, knob by knob.

use super::*;

fn sweep() -> Scene {
    rotviz_core::scene::preset("euler-sweep").unwrap()
}

fn plan(request: &RenderRequest, format: Option<Format>) -> Result<Plan, RequestError> {
    request.plan(&sweep(), format, &Caps::default())
}

#[test]
fn text_is_read_once_for_every_knob() {
    let mut r = RenderRequest::default();
    r.set(Knob::Size, " 320 X 180").unwrap();
    r.set(Knob::Sheet, "4x3").unwrap();
    r.set(Knob::Crop, "").unwrap();
    r.set(Knob::Width, "8cm").unwrap();
    assert_eq!(r.size, Some([320, 180]));
    assert_eq!(r.sheet, Some([4, 3]));
    assert_eq!(r.crop, Some(rotviz_core::scene::DEFAULT_CROP_MARGIN as f64));
    assert!((r.width.unwrap() - 8.0 * 72.0 / 2.54).abs() < 1e-9);
    for (knob, bad) in [
        (Knob::Size, "12"),
        (Knob::Size, "axb"),
        (Knob::Frames, "-1"),
        (Knob::Still, "nan"),
        (Knob::Width, "8 furlongs"),
    ] {
        let e = r.set(knob, bad).unwrap_err();
        assert_eq!(e.knobs(), [knob], "{bad}");
    }
}

/// A plot is 250 pixels a series high, 300 at least and 1400 at most, as its help says.
#[test]
fn a_plot_is_250_pixels_a_series_high_from_300_to_1400() {
    let height = |names: &[&str]| {
        let request = PlotRequest {
            series: Some(names.iter().map(|n| n.to_string()).collect()),
            ..Default::default()
        };
        request.plan(&sweep(), Format::Png).unwrap().size()
    };
    assert_eq!(height(&["omega"]), [1280, 300]);
    assert_eq!(height(&["omega", "energy"]), [1280, 500]);
    assert_eq!(
        height(&[
            "omega",
            "energy",
            "euler",
            "euler_parameters",
            "cayley_klein"
        ]),
        [1280, 1250]
    );
}

#[test]
fn a_still_plans_one_frame_at_the_requested_size() {
    let request = RenderRequest {
        still: Some(1.0),
        size: Some([320, 180]),
        scale: Some(2.0),
        ..Default::default()
    };
    let plan = plan(&request, Some(Format::Png)).unwrap();
    assert!(matches!(plan.product(), Product::Still(t) if *t == 1.0));
    assert_eq!((plan.size(), plan.frames()), ([640, 360], 1));
}

#[test]
fn an_animation_takes_its_frames_and_the_sweeps_hold() {
    let request = RenderRequest {
        frames: Some(30),
        ..Default::default()
    };
    let plan = plan(&request, Some(Format::Apng)).unwrap();
    let Product::Frames { animation } = plan.product() else {
        panic!("frames expected")
    };
    assert_eq!((plan.frames(), animation.times.count), (30, 30));
    assert_eq!(animation.hold, 1.0);
}

#[test]
fn misplaced_or_out_of_range_knobs_are_refused_by_name() {
    let refused = |request: RenderRequest, format| match plan(&request, format) {
        Err(e) => e,
        other => panic!("expected a refusal, got {other:?}"),
    };
    let e = refused(
        RenderRequest {
            still: Some(1.0),
            frames: Some(3),
            ..Default::default()
        },
        Some(Format::Png),
    );
    assert_eq!(e.knobs(), [Knob::Frames, Knob::Fps]);
    assert!(e.to_string().starts_with("frames and fps is for"), "{e}");
    let e = refused(
        RenderRequest {
            quality: Some(50),
            ..Default::default()
        },
        Some(Format::Gif),
    );
    assert_eq!(e.knobs(), [Knob::Quality]);
    let e = refused(
        RenderRequest {
            quality: Some(300),
            ..Default::default()
        },
        Some(Format::Mp4),
    );
    assert_eq!(e.to_string(), "quality must be 0 to 100, got 300");
    let e = refused(
        RenderRequest {
            still: Some(1e9),
            ..Default::default()
        },
        Some(Format::Png),
    );
    assert!(e.to_string().contains("duration"), "{e}");
    let e = refused(
        RenderRequest {
            msaa: Some(2),
            ..Default::default()
        },
        None,
    );
    assert_eq!(
        e.worded(&|k| format!("<{}>", k.name())),
        "<msaa> must be 1 or 4, got 2"
    );
    let e = refused(
        RenderRequest {
            still: Some(1.0),
            ..Default::default()
        },
        Some(Format::Gif),
    );
    assert!(e.to_string().contains("is an animation"), "{e}");
    let e = refused(RenderRequest::default(), Some(Format::Svg));
    assert!(e.to_string().contains("holds one figure"), "{e}");
    for points in [0.0, -28.0, 1e9 * 72.0] {
        let e = refused(
            RenderRequest {
                still: Some(1.0),
                width: Some(points),
                ..Default::default()
            },
            Some(Format::Svg),
        );
        assert_eq!(e.knobs(), [Knob::Width], "{points}");
        assert!(e.to_string().contains("at most 1 m"), "{e}");
    }
}

#[test]
fn work_over_the_limits_names_the_knob_that_asked_for_it() {
    let request = RenderRequest {
        frames: Some(2_000_000),
        ..Default::default()
    };
    let e = plan(&request, Some(Format::Apng)).unwrap_err();
    assert_eq!(e.refusal(), Refusal::OverBudget);
    assert_eq!(e.knobs(), [Knob::Frames]);
    let m = e.to_string();
    assert!(
        m.starts_with("frames 2000000: ") && m.contains("max_frames"),
        "{m}"
    );
    let caps = Caps {
        max_frames: Some(10),
        max_pixels: None,
        owner: "this service",
    };
    let e = request
        .clone()
        .plan(&sweep(), Some(Format::Apng), &caps)
        .unwrap_err();
    assert_eq!(e.refusal(), Refusal::OverBudget);
    let few = RenderRequest {
        frames: Some(20),
        ..Default::default()
    };
    let e = few.plan(&sweep(), Some(Format::Apng), &caps).unwrap_err();
    assert_eq!(e.refusal(), Refusal::OverCap);
    assert!(e.to_string().contains("this service's limit of 10"), "{e}");
}
