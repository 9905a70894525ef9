//! The stable interface of GLSL scene shaders: the names a GL host binds by, chosen by
//! phongkit and the same in every scene and stage (naga's own depend on type handles:
//! `type_3_block_2Fragment`, `_group_0_binding_2_fs`, `_vs2fs_location0`).
//!
//! | what | name |
//! |---|---|
//! | vertex inputs, locations 0 and 1 | `phong_vertex_position`, `phong_vertex_normal` (world space) |
//! | vertex to fragment, locations 0 and 1 | `phong_world_position`, `phong_normal` |
//! | fragment output, location 0 | `phong_color` |
//! | uniform block of binding b | `PhongSceneBlock` (0), `PhongMaterialBlock` (1), `PhongDirectionalLightsBlock` (2), `PhongPointLightsBlock` (3), `PhongSpotLightsBlock` (4), `PhongTransformBlock` (11); in the compute stage `PhongLightsBlock` (2); storage blocks likewise (`PhongFragmentsBlock`, `PhongSceneCountsBlock` (12), ...) |
//! | its instance | the WGSL variable's name: `phong_scene`, `phong_material`, `phong_directional_lights`, `phong_point_lights`, `phong_spot_lights`, `phong_transform` |
//!
//! GLSL 330 and ES 300 have no `binding =`: a host binds each block by its name
//! (`glGetUniformBlockIndex(program, "PhongSceneBlock")`, `glUniformBlockBinding`).

/// naga's varying names and phongkit's, by stage direction and location.
pub(super) const VARYINGS: [(&str, &str); 5] = [
    ("_p2vs_location0", "phong_vertex_position"),
    ("_p2vs_location1", "phong_vertex_normal"),
    ("_vs2fs_location0", "phong_world_position"),
    ("_vs2fs_location1", "phong_normal"),
    ("_fs2p_location0", "phong_color"),
];

/// The block name for the variable `name`: `phong_point_lights` -> `PhongPointLightsBlock`.
pub fn block_name(name: &str) -> String {
    let mut out = String::new();
    for word in name.split('_').filter(|w| !w.is_empty()) {
        let mut chars = word.chars();
        if let Some(first) = chars.next() {
            out.extend(first.to_uppercase());
            out.push_str(chars.as_str());
        }
    }
    out.push_str("Block");
    out
}

/// `text` with every whole identifier that is a key of `names` replaced by its value
/// (identifiers: runs of ASCII letters, digits and `_`; nothing inside one is touched).
pub(super) fn rename(text: &str, names: &[(String, String)]) -> String {
    let mut out = String::with_capacity(text.len());
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        match names.iter().find(|(from, _)| from == word) {
            Some((_, to)) => out.push_str(to),
            None => out.push_str(word),
        }
        word.clear();
    };
    for c in text.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_identifiers_are_renamed_and_nothing_else() {
        let names = [(
            "_vs2fs_location0".to_string(),
            "phong_world_position".to_string(),
        )];
        assert_eq!(
            rename(
                "in vec3 _vs2fs_location0; x__vs2fs_location0 = _vs2fs_location01;",
                &names
            ),
            "in vec3 phong_world_position; x__vs2fs_location0 = _vs2fs_location01;"
        );
        assert_eq!(block_name("phong_point_lights"), "PhongPointLightsBlock");
        assert_eq!(block_name("phong_scene"), "PhongSceneBlock");
    }
}
