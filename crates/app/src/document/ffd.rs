//! The exact free-form deformation of a document's volumes (Lasser 1991, Theorem 2/4): each
//! embedded surface G(u, v) in the lattice's parameter cube composed with the lattice F,
//! F∘G, a tensor Bézier patch of degree ((l+m+n)·p, (l+m+n)·q) for a degree-(p, q) patch in a
//! degree-(l, m, n) lattice — computed by [`blossom::compose::compose`], as the renderer and
//! the editor do. Here without the editor's caches, for the exporters.

use super::Volume;
use super::objects::tensor_object3;
use blossom::compose::{InnerMap, compose};
use blossom::glam::DVec3;
use blossom::tensor::TensorMap;

/// The exact deformed patches lattice ∘ embedded\[k\] of `volume` (Lasser Theorem 2, rational
/// by Theorem 4 when the lattice or a patch is weighted), in the order of `embedded`. `what`
/// names the volume (`volumes[0]`) in the messages.
pub fn deformed_patches(what: &str, volume: &Volume) -> Result<Vec<TensorMap<DVec3>>, String> {
    let lattice = tensor_object3(&format!("{what}.lattice"), &volume.lattice).map_err(|e| e.0)?;
    volume
        .embedded
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let ew = format!("{what}.embedded[{k}]");
            let inner = tensor_object3(&ew, e).map_err(|e| e.0)?;
            compose(&lattice, &InnerMap::from_map(&inner)).map_err(|e| format!("{ew}: {e}"))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::Document;

    #[test]
    fn the_vase_deforms_to_eight_exact_degree_18_patches() {
        let path = format!("{}/../../assets/ffd-vase.json", env!("CARGO_MANIFEST_DIR"));
        let doc = Document::load(std::path::Path::new(&path)).unwrap();
        let v = &doc.volumes[0];
        let patches = deformed_patches("volumes[0]", v).unwrap();
        assert_eq!(patches.len(), 8);
        let lattice = tensor_object3("lattice", &v.lattice).unwrap();
        for (p, e) in patches.iter().zip(&v.embedded) {
            assert_eq!(p.degree(), [18, 18]);
            let g = tensor_object3("embedded", e).unwrap();
            // F(G(u, v)) by de Casteljau on both nets, independently of the composition.
            for (u, w) in [(0.0, 0.0), (0.3, 0.7), (1.0, 0.25), (0.9, 1.0)] {
                let q = g.eval(&[u, w]).unwrap();
                let want = lattice.eval(&[q.x, q.y, q.z]).unwrap();
                let got = p.eval(&[u, w]).unwrap();
                assert!((got - want).length() < 1e-12, "{got} vs {want}");
            }
        }
        let bad = Volume {
            name: String::new(),
            lattice: v.embedded[0].clone(),
            embedded: v.embedded.clone(),
            color: None,
        };
        let e = deformed_patches("volumes[3]", &bad).unwrap_err();
        assert!(e.contains("volumes[3]"), "{e}");
    }
}
