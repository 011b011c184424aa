//! The page's address: `#scene=NAME&workspace=W&lesson=L&renderer=R`, read into an
//! [`Address`]. Apart from the browser's APIs, so that its tests also run natively: the main
//! workspace's `tests/tests/web_address.rs` compiles this file into its test binary, and
//! `cargo test --workspace` (CI) runs them.

use blossom_app::document::Workspace;

/// What the page's address asks for: `#scene=NAME&workspace=W&lesson=L&renderer=R`.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct Address {
    /// `#scene=NAME`: the example scene to open.
    pub(crate) scene: Option<String>,
    /// `&workspace=W`.
    pub(crate) workspace: Option<Workspace>,
    /// `#lesson=L`: the lesson to start.
    pub(crate) lesson: Option<String>,
    /// `&renderer=R`.
    pub(crate) renderer: Renderer,
}

/// Which graphics interface the page asks the browser for (`&renderer=…`).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Renderer {
    /// WebGPU where the browser gives the page an adapter, else WebGL2 (`webgpu`, the
    /// default).
    #[default]
    WebGpu,
    /// WebGL2 only (`webgl2`): every current browser has it.
    WebGl2,
}

/// Reads the page's address (`location.hash`); an error names the part it cannot use.
pub(crate) fn parse_hash(hash: &str) -> Result<Address, String> {
    let mut a = Address::default();
    for part in hash
        .trim_start_matches('#')
        .split('&')
        .filter(|p| !p.is_empty())
    {
        let (k, v) = part.split_once('=').unwrap_or((part, ""));
        // Only names: letters, digits, '-' and '_' (no paths, no URLs).
        let name = !v.is_empty()
            && v.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        match k {
            "scene" => {
                if !name {
                    return Err(format!(
                        "#scene=\"{v}\" is not the name of an example scene"
                    ));
                }
                a.scene = Some(v.to_string());
            }
            "lesson" => {
                if !name {
                    return Err(format!("#lesson=\"{v}\" is not the name of a lesson"));
                }
                a.lesson = Some(v.to_string());
            }
            "workspace" => {
                a.workspace = Some(match v {
                    "composition" => Workspace::Composition,
                    "ffd" => Workspace::Ffd,
                    "triangles" => Workspace::Triangles,
                    _ => {
                        return Err(format!(
                            "#workspace=\"{v}\": use composition, ffd or triangles"
                        ));
                    }
                });
            }
            "renderer" => {
                a.renderer = match v {
                    "webgl2" => Renderer::WebGl2,
                    "webgpu" => Renderer::WebGpu,
                    _ => return Err(format!("#renderer=\"{v}\": use webgl2 or webgpu")),
                };
            }
            _ => return Err(format!("the page address has an unknown part \"{k}\"")),
        }
    }
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_parse_with_named_errors() {
        assert_eq!(parse_hash(""), Ok(Address::default()));
        let a = parse_hash("#scene=theorem11-morgan-scott&workspace=triangles").unwrap();
        assert_eq!(a.scene.as_deref(), Some("theorem11-morgan-scott"));
        assert_eq!(a.workspace, Some(Workspace::Triangles));
        assert!(parse_hash("#scene=../x").unwrap_err().contains("../x"));
        assert!(
            parse_hash("#workspace=3d")
                .unwrap_err()
                .contains("composition")
        );
        assert!(parse_hash("#zoom=2").unwrap_err().contains("zoom"));
        assert_eq!(
            parse_hash("#lesson=02").unwrap().lesson.as_deref(),
            Some("02")
        );
        assert!(parse_hash("#lesson=").is_err());
        assert_eq!(parse_hash("").unwrap().renderer, Renderer::WebGpu);
        assert_eq!(
            parse_hash("#scene=x&renderer=webgl2").unwrap().renderer,
            Renderer::WebGl2
        );
        assert!(
            parse_hash("#renderer=vulkan")
                .unwrap_err()
                .contains("webgpu")
        );
    }
}
