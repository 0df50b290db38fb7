// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// glTF 2.0 export of a clip: the rig of export_rig.h (nodes head, leftEye,
// rightEye; the eyes children of the head) and one animation with a LINEAR
// rotation sampler per node, one key per frame at time index / fps. The
// container is written by TinyGLTF (Debian's libtinygltf-dev), not by hand.
// docs/export.md describes the file.

#ifndef HEADEYE_EXPORT_GLTF_WRITER_H_
#define HEADEYE_EXPORT_GLTF_WRITER_H_

#include <memory>
#include <ostream>

#include "headeye/export/frame_writer.h"
#include "headeye/export/named_rig.h"

namespace headeye::exporter {

enum class GltfContainer {
  kJson,    // .gltf: JSON text, the buffer embedded as a base64 data URI.
  kBinary,  // .glb: binary container, the buffer in its BIN chunk.
};

// A writer that buffers every frame and writes the whole file to `out`
// (which must outlive it) on Finish. Frames must arrive with consecutive
// indices; the first may be any (--start-frame), and the keys keep their
// clip times index / fps. Finish fails with FAILED_PRECONDITION for an
// empty clip and DATA_LOSS when the stream fails.
std::unique_ptr<FrameWriter> MakeGltfWriter(GltfContainer container,
                                            std::ostream* out);
// The same for `rig`: its bones' names, rest rotations (node rotations)
// and offsets, each animated rotation rest * delta, the neck carrying
// rig.neck_share of the head's rotation when it is in the rig; lid joints
// only where the rig has them.
std::unique_ptr<FrameWriter> MakeGltfWriter(GltfContainer container,
                                            std::ostream* out,
                                            const NamedRig& rig);

// VRM Animation (.vrma): a GLB with the VRMC_vrm_animation extension
// (specVersion "1.0"), VRM 1.0's axes (Y up, facing +Z, the character's
// left +X): humanoid bones hips (still, at the file's root), neck (when
// rig.neck_share > 0), head, leftEye and rightEye, each with a rotation
// track, and the preset expression blink (eyelid_closure) as its node's
// translation x. `rig` gives the node names, offsets and the neck share;
// the humanoid names are VRM's whatever the bones are called.
std::unique_ptr<FrameWriter> MakeVrmaWriter(std::ostream* out,
                                            const NamedRig& rig);

}  // namespace headeye::exporter

#endif  // HEADEYE_EXPORT_GLTF_WRITER_H_
