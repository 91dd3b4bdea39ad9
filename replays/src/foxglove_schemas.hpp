#pragma once
/// Foxglove's published JSON schemas (@foxglove/schemas 2.1.0, from replays/schemas/), the
/// definitions Foxglove and Lichtblick validate and parse /tf, /scene and /robot with.

namespace catchsim::replay {

extern const char* const kFrameTransformsSchema;  ///< foxglove.FrameTransforms
extern const char* const kSceneUpdateSchema;      ///< foxglove.SceneUpdate
extern const char* const kRawImageSchema;         ///< foxglove.RawImage
extern const char* const kCameraCalibrationSchema;  ///< foxglove.CameraCalibration
extern const char* const kImageAnnotationsSchema;   ///< foxglove.ImageAnnotations

}  // namespace catchsim::replay
