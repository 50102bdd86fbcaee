//! Triangle meshes from files (binary and ASCII STL, Wavefront OBJ), checked to bound a solid:
//! finite, closed, consistently wound outward, within the size limits.

use std::path::Path;

use glam::DVec3;

/// Largest mesh file read.
pub const MAX_MESH_BYTES: u64 = 64 << 20;
/// Most triangles in a mesh.
pub const MAX_MESH_TRIANGLES: usize = 1_000_000;

/// Reads the mesh at `path` (by its extension: `.stl` or `.obj`, any case) and checks it. The
/// error says what is wrong and where (a triangle's number counts from 1, in file order).
pub fn read_mesh(path: &Path) -> Result<Vec<[DVec3; 3]>, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read the mesh: {e}"))?;
    let mut bytes = Vec::new();
    file.take(MAX_MESH_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read the mesh: {e}"))?;
    if bytes.len() as u64 > MAX_MESH_BYTES {
        return Err(format!(
            "the mesh file is larger than {} MiB",
            MAX_MESH_BYTES >> 20
        ));
    }
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let triangles = match extension.as_str() {
        "stl" => parse_stl(&bytes)?,
        "obj" => parse_obj(&bytes)?,
        _ => {
            return Err(
                "a mesh is an STL (.stl, binary or ASCII) or Wavefront OBJ (.obj) file".into(),
            );
        }
    };
    check_solid(&triangles)?;
    Ok(triangles)
}

/// Binary STL when its size is that of its triangle count, else ASCII (`solid …`).
pub fn parse_stl(bytes: &[u8]) -> Result<Vec<[DVec3; 3]>, String> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        if 84 + 50 * count == bytes.len() as u64 {
            if count as usize > MAX_MESH_TRIANGLES {
                return Err(too_many(count as usize));
            }
            let f = |at: usize| {
                f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as f64
            };
            return Ok((0..count as usize)
                .map(|i| {
                    // 12 bytes of normal (ignored: the winding says the outside), then corners.
                    let base = 84 + 50 * i + 12;
                    std::array::from_fn(|k| {
                        let at = base + 12 * k;
                        DVec3::new(f(at), f(at + 4), f(at + 8))
                    })
                })
                .collect());
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        "not a binary STL (its size does not match its triangle count) nor ASCII text".to_string()
    })?;
    if !text.trim_start().starts_with("solid") {
        return Err("not a binary STL (its size does not match its triangle count) nor an ASCII one (`solid …`)".into());
    }
    let mut triangles = Vec::new();
    let mut corners: Vec<DVec3> = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vertex") => {
                let v = three_numbers(&mut words)
                    .ok_or_else(|| format!("line {}: `vertex` needs three numbers", number + 1))?;
                corners.push(v);
            }
            Some("endloop") => {
                if corners.len() != 3 {
                    return Err(format!(
                        "line {}: a facet has {} vertices; STL facets are triangles",
                        number + 1,
                        corners.len()
                    ));
                }
                triangles.push([corners[0], corners[1], corners[2]]);
                corners.clear();
                if triangles.len() > MAX_MESH_TRIANGLES {
                    return Err(too_many(triangles.len()));
                }
            }
            _ => {}
        }
    }
    Ok(triangles)
}

fn three_numbers<'a>(words: &mut impl Iterator<Item = &'a str>) -> Option<DVec3> {
    let mut next = || words.next()?.parse::<f64>().ok();
    Some(DVec3::new(next()?, next()?, next()?))
}

fn too_many(count: usize) -> String {
    format!("the mesh has {count} triangles or more, over the limit of {MAX_MESH_TRIANGLES}")
}

/// Wavefront OBJ: `v x y z` and `f i j k …` (1-based or negative indices, `i/t/n` forms);
/// polygons are split into triangles as fans.
pub fn parse_obj(bytes: &[u8]) -> Result<Vec<[DVec3; 3]>, String> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| format!("an OBJ file is text; byte {} is not UTF-8", e.valid_up_to()))?;
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut triangles = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let line_no = number + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let v = three_numbers(&mut words)
                    .ok_or_else(|| format!("line {line_no}: `v` needs three numbers"))?;
                vertices.push(v);
            }
            Some("f") => {
                let corners: Vec<DVec3> = words
                    .map(|w| {
                        let index: i64 = w
                            .split('/')
                            .next()
                            .and_then(|i| i.parse().ok())
                            .ok_or_else(|| format!("line {line_no}: `{w}` is not a vertex index"))?;
                        let resolved = if index < 0 {
                            vertices.len() as i64 + index
                        } else {
                            index - 1
                        };
                        usize::try_from(resolved)
                            .ok()
                            .and_then(|i| vertices.get(i).copied())
                            .ok_or_else(|| {
                                format!(
                                    "line {line_no}: vertex {index} does not exist ({} defined so far)",
                                    vertices.len()
                                )
                            })
                    })
                    .collect::<Result<_, _>>()?;
                if corners.len() < 3 {
                    return Err(format!(
                        "line {line_no}: a face needs at least three vertices"
                    ));
                }
                for k in 1..corners.len() - 1 {
                    triangles.push([corners[0], corners[k], corners[k + 1]]);
                }
                if triangles.len() > MAX_MESH_TRIANGLES {
                    return Err(too_many(triangles.len()));
                }
            }
            _ => {}
        }
    }
    Ok(triangles)
}

/// Checks that the triangles bound a solid: every coordinate finite, no triangle of zero area,
/// every edge shared by exactly two triangles that run along it in opposite directions (closed
/// and consistently wound), and a positive volume (wound outward).
pub fn check_solid(triangles: &[[DVec3; 3]]) -> Result<(), String> {
    if triangles.len() < 4 {
        return Err(format!(
            "a closed mesh has at least 4 triangles, this one {}",
            triangles.len()
        ));
    }
    if triangles.len() > MAX_MESH_TRIANGLES {
        return Err(too_many(triangles.len()));
    }
    let scale = triangles
        .iter()
        .flatten()
        .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
    for (i, t) in triangles.iter().enumerate() {
        if t.iter().any(|p| !p.is_finite()) {
            return Err(format!("triangle {}: a coordinate is not finite", i + 1));
        }
        let area = (t[1] - t[0]).cross(t[2] - t[0]).length();
        if area.is_nan() || area <= 1e-24 * scale * scale {
            return Err(format!(
                "triangle {} has zero area ({})",
                i + 1,
                corners_text(t)
            ));
        }
    }
    // Vertices are welded where their coordinates are equal bit for bit (as STL repeats them),
    // and edges matched, by sorting rather than hashing: a million triangles in a fraction of
    // the time, and no input can make it quadratic.
    let indexed = weld(triangles);
    // Each directed edge (from, to) with the triangle and side that run along it, in order.
    let mut directed: Vec<(usize, usize, usize, usize)> = indexed
        .iter()
        .enumerate()
        .flat_map(|(i, t)| (0..3).map(move |k| (t[k], t[(k + 1) % 3], i, k)))
        .collect();
    directed.sort_unstable();
    // The first side, in the triangles' order, that runs along an edge an earlier one ran along
    // in the same direction.
    let repeated = directed
        .windows(2)
        .filter(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
        .map(|w| (w[1].2, w[1].3, (w[1].0, w[1].1)))
        .min();
    if let Some((i, k, edge)) = repeated {
        let first = directed[directed.partition_point(|d| (d.0, d.1) < edge)].2;
        let (a, b) = (triangles[i][k], triangles[i][(k + 1) % 3]);
        return Err(format!(
            "triangle {} runs along the edge {} → {} in the same direction as triangle {}: a flipped face, or an edge shared by more than two",
            i + 1,
            point_text(a),
            point_text(b),
            first + 1
        ));
    }
    let runs_along = |from: usize, to: usize| {
        let at = directed.partition_point(|d| (d.0, d.1) < (from, to));
        directed.get(at).is_some_and(|d| (d.0, d.1) == (from, to))
    };
    for (i, t) in indexed.iter().enumerate() {
        for k in 0..3 {
            if !runs_along(t[(k + 1) % 3], t[k]) {
                let (a, b) = (triangles[i][k], triangles[i][(k + 1) % 3]);
                return Err(format!(
                    "the mesh is open: the edge {} → {} of triangle {} has no neighbour",
                    point_text(a),
                    point_text(b),
                    i + 1
                ));
            }
        }
    }
    let (_, volume) = crate::dynamics::MassProperties::of_polyhedron(triangles, 1.0);
    if volume.is_nan() || volume <= 0.0 {
        return Err(format!(
            "the mesh encloses a volume of {} (zero or negative: its faces are wound inward, clockwise seen from outside?)",
            crate::text::short_number(volume)
        ));
    }
    Ok(())
}

/// Each triangle's corners as vertex numbers, equal where the coordinates are equal bit for
/// bit (−0 and +0 alike).
fn weld(triangles: &[[DVec3; 3]]) -> Vec<[usize; 3]> {
    let keys: Vec<[u64; 3]> = triangles
        .iter()
        .flatten()
        .map(|p| p.to_array().map(|c| (c + 0.0).to_bits()))
        .collect();
    let mut order: Vec<usize> = (0..keys.len()).collect();
    order.sort_unstable_by_key(|&i| keys[i]);
    let mut ids = vec![0usize; keys.len()];
    let mut id = 0;
    for (n, &i) in order.iter().enumerate() {
        if n > 0 && keys[i] != keys[order[n - 1]] {
            id += 1;
        }
        ids[i] = id;
    }
    ids.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn point_text(p: DVec3) -> String {
    format!(
        "({}, {}, {})",
        crate::text::short_number(p.x),
        crate::text::short_number(p.y),
        crate::text::short_number(p.z)
    )
}

fn corners_text(t: &[DVec3; 3]) -> String {
    t.iter()
        .map(|p| point_text(*p))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit tetrahedron, wound outward, as OBJ text.
    const TETRA_OBJ: &str =
        "# a tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

    fn binary_stl(triangles: &[[DVec3; 3]]) -> Vec<u8> {
        let mut out = vec![0u8; 80];
        out.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            out.extend([0u8; 12]);
            for p in t {
                for c in p.to_array() {
                    out.extend((c as f32).to_le_bytes());
                }
            }
            out.extend([0u8; 2]);
        }
        out
    }

    #[test]
    fn obj_and_stl_read_the_same_solid() {
        let obj = parse_obj(TETRA_OBJ.as_bytes()).unwrap();
        check_solid(&obj).unwrap();
        let stl = parse_stl(&binary_stl(&obj)).unwrap();
        assert_eq!(stl, obj);
        let ascii: String = std::iter::once("solid t\n".to_string())
            .chain(obj.iter().map(|t| {
                let v: Vec<String> = t
                    .iter()
                    .map(|p| format!("vertex {} {} {}\n", p.x, p.y, p.z))
                    .collect();
                format!(
                    "facet normal 0 0 0\nouter loop\n{}endloop\nendfacet\n",
                    v.concat()
                )
            }))
            .chain(std::iter::once("endsolid t\n".to_string()))
            .collect();
        assert_eq!(parse_stl(ascii.as_bytes()).unwrap(), obj);
    }

    #[test]
    fn an_obj_with_normals_textures_groups_and_materials_is_the_same_solid() {
        // A unit cube as quads, bare, and again with everything else an exporter writes.
        let corners = "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n\
                       v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n";
        let faces = [
            [1, 4, 3, 2],
            [5, 6, 7, 8],
            [1, 2, 6, 5],
            [2, 3, 7, 6],
            [3, 4, 8, 7],
            [4, 1, 5, 8],
        ];
        let plain: String = faces
            .iter()
            .map(|f| format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]))
            .collect();
        let dressed: String = faces
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let corner = |i: usize| match k % 3 {
                    0 => format!("{}/{}/{}", f[i], 1 + i % 3, 1 + k),
                    1 => format!("{}//{}", f[i], 1 + k),
                    _ => format!("{}/{}", f[i], 1 + i % 3),
                };
                format!(
                    "g side{k}\nusemtl steel\ns off\nf {} {} {} {}\n",
                    corner(0),
                    corner(1),
                    corner(2),
                    corner(3)
                )
            })
            .collect();
        let normals = "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 1 0 0\nvn 0 1 0\nvn -1 0 0\n";
        let header = "# exported\nmtllib cube.mtl\no Cube\n";
        let bare = parse_obj(format!("{corners}{plain}").as_bytes()).unwrap();
        let full = parse_obj(
            format!("{header}{corners}vt 0 0\nvt 1 0\nvt 1 1\n{normals}{dressed}").as_bytes(),
        )
        .unwrap();
        assert_eq!(bare.len(), 12);
        assert_eq!(full, bare);
        check_solid(&full).unwrap();
    }

    #[test]
    fn bad_meshes_name_the_first_bad_place() {
        let good = parse_obj(TETRA_OBJ.as_bytes()).unwrap();
        let mut open = good.clone();
        open.pop();
        let err = check_solid(&open).unwrap_err();
        assert!(err.contains("at least 4"), "{err}");
        let mut flipped = good.clone();
        flipped[2] = [good[2][0], good[2][2], good[2][1]];
        let err = check_solid(&flipped).unwrap_err();
        assert!(
            err.contains("triangle 3") && err.contains("same direction"),
            "{err}"
        );
        let inward: Vec<_> = good.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let err = check_solid(&inward).unwrap_err();
        assert!(err.contains("volume of -0.1666"), "{err}");
        let mut nan = good.clone();
        nan[1][2].y = f64::NAN;
        assert_eq!(
            check_solid(&nan).unwrap_err(),
            "triangle 2: a coordinate is not finite"
        );
        // A hole: one face replaced by a smaller one.
        let mut holed = good.clone();
        holed[3] = [good[3][0], good[3][1], (good[3][1] + good[3][2]) * 0.5];
        let err = check_solid(&holed).unwrap_err();
        assert!(
            err.contains("open") && err.contains("no neighbour"),
            "{err}"
        );
        let err = parse_obj(b"v 0 0 0\nf 1 2 3\n").unwrap_err();
        assert!(err.starts_with("line 2: vertex 2 does not exist"), "{err}");
    }
}
