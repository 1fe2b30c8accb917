# an ONNX detector config file
model: yolov8n.onnx
layout: yolov8
input_scale: 0.00392156862745098
class_index: 49
nms_iou: 0.5
mean: [0.4, 0.5, 0.6]
