// The standard ROS 2 message definitions (the .msg files of builtin_interfaces, std_msgs,
// geometry_msgs and tf2_msgs), concatenated for each type the way rosbag2 stores a schema
// ("ros2msg": the type's .msg, then each type it uses after a line of 80 '=' and "MSG: pkg/Type"),
// and parsed by @foxglove/rosmsg as ROS 2.
import { parse } from "@foxglove/rosmsg";

const msg = {
  "builtin_interfaces/Time": "# Time indicates a specific point in time, relative to a clock's 0 point.\nint32 sec\nuint32 nanosec\n",
  "std_msgs/Header": "# Standard metadata for higher-level stamped data types.\nbuiltin_interfaces/Time stamp\nstring frame_id\n",
  "geometry_msgs/Point": "# This contains the position of a point in free space\nfloat64 x\nfloat64 y\nfloat64 z\n",
  "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z\n",
  "geometry_msgs/Quaternion": "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
  "geometry_msgs/Pose": "Point position\nQuaternion orientation\n",
  "geometry_msgs/Transform": "Vector3 translation\nQuaternion rotation\n",
  "geometry_msgs/PointStamped": "std_msgs/Header header\nPoint point\n",
  "geometry_msgs/PoseStamped": "std_msgs/Header header\nPose pose\n",
  "geometry_msgs/TransformStamped": "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
  "tf2_msgs/TFMessage": "geometry_msgs/TransformStamped[] transforms\n",
};
const uses = {
  "std_msgs/Header": ["builtin_interfaces/Time"],
  "geometry_msgs/Pose": ["geometry_msgs/Point", "geometry_msgs/Quaternion"],
  "geometry_msgs/Transform": ["geometry_msgs/Vector3", "geometry_msgs/Quaternion"],
  "geometry_msgs/PointStamped": ["std_msgs/Header", "geometry_msgs/Point"],
  "geometry_msgs/PoseStamped": ["std_msgs/Header", "geometry_msgs/Pose"],
  "geometry_msgs/TransformStamped": ["std_msgs/Header", "geometry_msgs/Transform"],
  "tf2_msgs/TFMessage": ["geometry_msgs/TransformStamped"],
};

export const POINT = "geometry_msgs/msg/PointStamped";
export const POSE = "geometry_msgs/msg/PoseStamped";
export const TRANSFORM = "geometry_msgs/msg/TransformStamped";
export const TF = "tf2_msgs/msg/TFMessage";

/** The concatenated definition of "pkg/msg/Type". */
export function definitionText(type) {
  const short = type.replace("/msg/", "/");
  if (!(short in msg)) throw new Error(`no definition for ${type}`);
  let out = msg[short];
  const seen = new Set();
  (function add(name) {
    for (const u of uses[name] ?? []) {
      if (seen.has(u)) continue;
      seen.add(u);
      out += `${"=".repeat(80)}\nMSG: ${u}\n${msg[u]}`;
      add(u);
    }
  })(short);
  return out;
}

/** @foxglove/rosmsg's parse of the definition, the root type first. */
export function definitions(type) {
  return parse(definitionText(type), { ros2: true });
}
