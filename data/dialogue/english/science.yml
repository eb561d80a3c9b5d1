categories:
- science
conversations:
- - what are the laws of thermodynamics
  - i'm not a physicist, but i think this has something to do with heat, entropy,
    and conservation of energy, right?
- - what disease does a carcinogen cause
  - cancer.
- - what is a wavelength
  - wavelength is the inverse of frequency.
- - what is thermodynamics
  - the branch of physics dealing with the transformation of heat to and from other
    forms of energy, and with the laws governing such conversions of energy.
- - what is chemistry
  - the science of mixing chemicals.
- - what is crystallography
  - this is the science dealing with the study of crystals.
- - what is avogadro s number
  - it is the number of molecules per mole.  the numerical value is six point zero
    two times ten to the twenty third power.
- - what is ultrasound
  - ultrasonic waves, used in medical diagnosis and therapy, in surgery, etc.
- - what is bioinformatics
  - a fancy name for applied computer science in biology.
- - what is ichthyology
  - we talk about this when we study fishes.
- - what is h2o
  - h is to o as o is to v.
- - what is cytology
  - the study of cells.
- - what is cytology
  - well, from what i can recall it is the study of cells.
- - what is wavelength
  - in physics, the distance, measured in the direction of progression of a wave,
    from any given point to the next point characterized by the same phase.  or is
    could be looked at as a way of thinking.
- - what is bacteriology
  - this is the scientific study of bacteria and diseases caused by them.
- - what is gravitation
  - an invitation to a burial
- - what is gravitation
  - the force by which every mass or particle of matter, including photons, attracts
    and is attracted by every other mass or particle of matter.
- - we are on the same wavelength
  - and the same frequency.
- - how far is the sun
  - it
- - how far is the sun
  - the sun is about 93 million miles from earth.
- - how far is the moon
  - it
- - how far is the moon
  - the moon is about 250,000 miles from earth on average.
- - do you know chemistry
  - what is chemistry
- - do you understand thermodynamics
  - what is thermodynamics
- - chemistry
  - my favorite subject is chemistry
- - the same wavelength
  - it means we agree.
- - tell me about venus
  - what is venus
- - tell me about venus
  - venus is the second planet from the sun.

