<?xml version="1.0"?>
<package format="2">
  <name>opspace</name>
  <version>0.1.0</version>
  <description>
    Robot models of opspace: the PUMA 560 (Craig's modified-DH frames, AKB
    dynamics), the Nomad XR4000 base, the polishing tool, and the planar
    examples of the thesis. Load them as package://opspace/FILE.
  </description>
  <maintainer email="opspace@example.invalid">opspace developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
