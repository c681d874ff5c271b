format: wg2-robot-model/1
urdf: ""
