"""Trains yardstick's learned QR segmenter (U-Net / U-Net++) and exports it as ONNX for cv::dnn."""
