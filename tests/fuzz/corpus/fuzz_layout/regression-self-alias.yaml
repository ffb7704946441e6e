# The paper's doa0:cking station (Liu et al.): eight blue LEDs spaced uniformly
# on ty MakePaperStationLayout().
name: paper-station
landmarks:
 &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1,0, *a0, *a0]
a2: &* 