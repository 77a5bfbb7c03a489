# paper_repro dataset manifest.
#   name            dataset name (folder name under the data root)
#   description     where the shapes come from and how the ground truth is defined
#   label_kind      what `label` means: 'subject' (FAUST), 'class' (TOSCA), ...
#   synthetic       true for the built-in benchmark (no published value applies)
#   reference_id    shape whose vertices the correspondence files index into
#   reference_file  reference mesh (OFF, relative) when it is not one of the shapes
#   generator       program, version and options that produced these files
#   shapes          one entry per processed shape:
#     id            unique shape id
#     file          processed OFF (centred, area 1), relative to this manifest
#     label, split  retrieval label and split (fit / eval / all)
#     sha256        checksum of the processed file's bytes (verified on load)
#     vertices, faces                 counts of the processed mesh
#     correspondence_file, side_file  optional per-vertex integer files (one per line)
#     source        raw file the shape was prepared from (informational)
name: ellipsoids
description: ""
label_kind: class
synthetic: false
reference_id: ""
reference_file: ""
generator: ""
shapes:
  - id: shape_0
    file: meshes/shape_0.off
    label: a
    split: all
    sha256: ce7a68bfc77387d22043e35f3d3689ce6c76b1374d91b0ca2d239129be832ce4
    vertices: 162
    faces: 320
  - id: shape_1
    file: meshes/shape_1.off
    label: a
    split: all
    sha256: d7cd528a0233124cb084627c02ed55bf28b5efa48e8e38f9c90bed761d9ba475
    vertices: 162
    faces: 320
  - id: shape_2
    file: meshes/shape_2.off
    label: a
    split: all
    sha256: ff554142b86fbbb95cc924f243309c998c69d056888609acfbc1ec4441c0061b
    vertices: 162
    faces: 320
  - id: shape_3
    file: meshes/shape_3.off
    label: b
    split: all
    sha256: 23e1ebd25a5d1296105f3e07581b2071a469e63ad8c4f89124c047baca6186de
    vertices: 162
    faces: 320
  - id: shape_4
    file: meshes/shape_4.off
    label: b
    split: all
    sha256: 16620e4b50a317a3e7716a983cd0f331bfaebb09d97ae3e10b8b6598e3047323
    vertices: 162
    faces: 320
  - id: shape_5
    file: meshes/shape_5.off
    label: b
    split: all
    sha256: ff1f6cd500f3d7a76cd133dd66e38df3b27d4b9368a96432b26359da4976f3de
    vertices: 162
    faces: 320
