//! Triangle-mesh helpers: face lists, areas and closed-form test shapes.
//!
//! Positions are flat `f32` slices, three per vertex (x, y, z), z up, metres;
//! faces are vertex-index triples wound counter-clockwise seen from outside.

use glam::DVec3;

/// A triangle: three vertex indices, counter-clockwise seen from outside.
pub type Face = [u32; 3];

/// Position of vertex `v` in a flat `[x0, y0, z0, x1, ...]` slice, in f64.
#[inline]
pub fn vertex(positions: &[f32], v: u32) -> DVec3 {
    let i = v as usize * 3;
    DVec3::new(
        f64::from(positions[i]),
        f64::from(positions[i + 1]),
        f64::from(positions[i + 2]),
    )
}

/// Area of every face (m^2), in face order.
pub fn face_areas(positions: &[f32], faces: &[Face]) -> Vec<f64> {
    faces
        .iter()
        .map(|f| {
            let a = vertex(positions, f[0]);
            let b = vertex(positions, f[1]);
            let c = vertex(positions, f[2]);
            0.5 * (b - a).cross(c - a).length()
        })
        .collect()
}

/// An axis-aligned unit cube `[0,1]^3`: 8 vertices, 12 outward-wound faces.
///
/// Returns flat positions (x, y, z per vertex) and faces. Its volume is 1 m^3
/// and it rests on the ground plane z = 0.
///
/// ```
/// let (positions, faces) = humos_core::mesh::unit_cube();
/// assert_eq!((positions.len(), faces.len()), (24, 12));
/// ```
pub fn unit_cube() -> (Vec<f32>, Vec<Face>) {
    let positions = vec![
        0.0, 0.0, 0.0, // 0
        1.0, 0.0, 0.0, // 1
        1.0, 1.0, 0.0, // 2
        0.0, 1.0, 0.0, // 3
        0.0, 0.0, 1.0, // 4
        1.0, 0.0, 1.0, // 5
        1.0, 1.0, 1.0, // 6
        0.0, 1.0, 1.0, // 7
    ];
    let faces = vec![
        [0, 2, 1],
        [0, 3, 2], // bottom, normal -z
        [4, 5, 6],
        [4, 6, 7], // top, +z
        [0, 1, 5],
        [0, 5, 4], // front, -y
        [2, 3, 7],
        [2, 7, 6], // back, +y
        [1, 2, 6],
        [1, 6, 5], // right, +x
        [3, 0, 4],
        [3, 4, 7], // left, -x
    ];
    (positions, faces)
}

/// An icosphere of radius `radius` centred at `centre`, subdivided
/// `subdivisions` times (0 gives the 20-face icosahedron), faces wound
/// outward. Returns flat positions and faces.
pub fn icosphere(centre: [f64; 3], radius: f64, subdivisions: u32) -> (Vec<f32>, Vec<Face>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut points: Vec<DVec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| DVec3::from_array(*p).normalize())
    .collect();
    let mut faces: Vec<Face> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoint = std::collections::HashMap::new();
        let mut mid = |a: u32, b: u32, points: &mut Vec<DVec3>| -> u32 {
            let key = (a.min(b), a.max(b));
            *midpoint.entry(key).or_insert_with(|| {
                points.push(((points[a as usize] + points[b as usize]) * 0.5).normalize());
                (points.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let ab = mid(a, b, &mut points);
            let bc = mid(b, c, &mut points);
            let ca = mid(c, a, &mut points);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let centre = DVec3::from_array(centre);
    let positions = points
        .iter()
        .flat_map(|p| (centre + *p * radius).to_array().map(|x| x as f32))
        .collect();
    (positions, faces)
}
