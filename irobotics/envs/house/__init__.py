"""The MuJoCo house of Alban, Chen, Lin (iRobotics 2(3), 2019, Section V-B) for 2-D occupancy-grid mapping:
the procedural house (:mod:`.layout`, :mod:`.textures`, :mod:`.scene`), its ground-truth occupancy
(:mod:`.ground_truth`), offscreen rendering and sensors (:mod:`.sim`), the scripted tour (:mod:`.tour`) rendered
into a TUM RGB-D sequence (:mod:`.record`), ``irobotics/HouseExplore-v0`` (:mod:`.explore`) and its
frontier-exploration baseline (:mod:`.frontier`)."""
