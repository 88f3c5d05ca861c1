# The simulator: glTF scenes, the Embree fisheye renderer, trajectories and sensors (issues 3, 4).
