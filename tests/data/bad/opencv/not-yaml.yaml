camera_matrix: [unclosed
