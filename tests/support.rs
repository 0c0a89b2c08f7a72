//! The base-of-support hull and the ZMP's signed distance to it (METRICS.md
//! 6), on polygons whose distances are known by hand.

use glam::DVec2;
use humos_core::hull::ConvexHull2;
use humos_core::support::signed_distance_to_hull;

fn hull(points: &[(f64, f64)]) -> Option<ConvexHull2> {
    let mut p: Vec<DVec2> = points.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
    ConvexHull2::from_points(&mut p)
}

fn unit_square() -> ConvexHull2 {
    // Corners, points inside, points on the edges, a repeated corner.
    hull(&[
        (0.5, 0.5),
        (1.0, 1.0),
        (0.25, 0.0),
        (0.0, 0.0),
        (1.0, 0.75),
        (0.0, 1.0),
        (0.9, 0.1),
        (1.0, 0.0),
        (0.5, 1.0),
        (0.0, 0.0),
        (0.0, 0.3),
    ])
    .expect("a square")
}

#[track_caller]
fn assert_distance(hull: &ConvexHull2, point: (f64, f64), signed: f64) {
    let d = signed_distance_to_hull(DVec2::new(point.0, point.1), hull);
    assert!(
        (d.signed_m - signed).abs() < 1e-15,
        "{point:?}: signed {} want {signed}",
        d.signed_m
    );
    if signed > 0.0 {
        assert_eq!(d.outside_m, d.signed_m, "{point:?}: outside");
    } else {
        assert_eq!(d.outside_m, 0.0, "{point:?}: not outside");
    }
}

#[test]
fn hull_of_a_square_with_points_inside_and_on_edges_is_its_corners_ccw() {
    let square = unit_square();
    let corners: Vec<(f64, f64)> = square.vertices().iter().map(|v| (v.x, v.y)).collect();
    assert_eq!(corners, [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    assert_eq!(square.area(), 1.0);
    assert_eq!(square.edges().count(), 4);
}

#[test]
fn fewer_than_three_points_or_collinear_points_have_no_hull() {
    assert!(hull(&[]).is_none());
    assert!(hull(&[(0.0, 0.0), (1.0, 0.0)]).is_none());
    assert!(hull(&[(0.0, 0.0), (0.5, 0.5), (1.0, 1.0), (0.25, 0.25)]).is_none());
    assert!(hull(&[(2.0, 3.0); 5]).is_none());
}

#[test]
fn signed_distance_is_negative_inside_by_the_nearest_edge() {
    let square = unit_square();
    assert_distance(&square, (0.5, 0.5), -0.5);
    assert_distance(&square, (0.5, 0.25), -0.25);
    assert_distance(&square, (0.125, 0.75), -0.125);
    assert_distance(&square, (0.875, 0.5), -0.125);
    assert_distance(&square, (0.5, 0.9375), -0.0625);
}

#[test]
fn signed_distance_is_zero_on_the_boundary() {
    let square = unit_square();
    for p in [
        (0.5, 0.0),
        (1.0, 0.25),
        (0.75, 1.0),
        (0.0, 0.5),
        (0.0, 0.0),
        (1.0, 1.0),
    ] {
        assert_distance(&square, p, 0.0);
    }
}

#[test]
fn signed_distance_outside_is_euclidean_to_the_nearest_edge_or_corner() {
    let square = unit_square();
    // Beside an edge: the perpendicular distance.
    assert_distance(&square, (1.5, 0.5), 0.5);
    assert_distance(&square, (0.25, -0.125), 0.125);
    assert_distance(&square, (-2.0, 0.75), 2.0);
    assert_distance(&square, (0.5, 3.0), 2.0);
    // Diagonally off a corner: the distance to the corner (3-4-5 triangles).
    assert_distance(&square, (1.3, 1.4), 0.5);
    assert_distance(&square, (-0.6, -0.8), 1.0);
    assert_distance(&square, (4.0, -4.0), 5.0);
    // Off a corner but beside an edge's extension: still the corner.
    let d = signed_distance_to_hull(DVec2::new(2.0, 2.0), &square);
    assert!((d.signed_m - 2f64.sqrt()).abs() < 1e-15);
}

#[test]
fn signed_distance_uses_the_outward_normals_of_slanted_edges() {
    // A diamond of half-diagonal 1 around (0, 1): edges at 45 degrees, the
    // centre 1/sqrt(2) from each.
    let diamond =
        hull(&[(0.0, 0.0), (1.0, 1.0), (0.0, 2.0), (-1.0, 1.0), (0.0, 1.0)]).expect("a diamond");
    assert_eq!(diamond.vertices().len(), 4);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let inside = signed_distance_to_hull(DVec2::new(0.0, 1.0), &diamond);
    assert!((inside.signed_m + s).abs() < 1e-14, "{inside:?}");
    let outside = signed_distance_to_hull(DVec2::new(1.0, 0.0), &diamond);
    assert!((outside.signed_m - s).abs() < 1e-14, "{outside:?}");
    assert_eq!(outside.outside_m, outside.signed_m);
    // A right triangle: (0.25, 0.25) is 0.25 from both legs and
    // (1 - 0.5) / sqrt(2) from the hypotenuse x + y = 1.
    let triangle = hull(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]).expect("a triangle");
    let d = signed_distance_to_hull(DVec2::new(0.25, 0.25), &triangle);
    assert!((d.signed_m + 0.25).abs() < 1e-15, "{d:?}");
    let d = signed_distance_to_hull(DVec2::new(0.4, 0.45), &triangle);
    assert!((d.signed_m + 0.15 / 2f64.sqrt()).abs() < 1e-14, "{d:?}");
}
