/PROG  TEEFILLET
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "seampath";
FILE_NAME	= ;
VERSION		= 0;
LINE_COUNT	= 9;
PROTECT		= READ_WRITE;
TCD:  STACK_SIZE	= 0,
      TASK_PRIORITY	= 50,
      TIME_SLICE	= 0,
      BUSY_LAMP_OFF	= 0,
      ABORT_REQUEST	= 0,
      PAUSE_REQUEST	= 0;
DEFAULT_GROUP	= 1,*,*,*,*;
CONTROL_CODE	= 00000000 00000000;
/MN
   1:  UFRAME_NUM=0 ;
   2:  UTOOL_NUM=1 ;
   3:J P[1] 100% CNT100 ;
   4:L P[2] 150mm/sec FINE ;
   5:  Arc Start[2] ;
   6:L P[3] 8mm/sec CNT50 ;
   7:L P[4] 8mm/sec FINE ;
   8:  Arc End[2] ;
   9:L P[5] 200mm/sec FINE ;
/POS
P[1]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X = 164.6447  mm,	Y = 700.0000  mm,	Z = -614.6447  mm,
	W = -135.000000 deg,	P = 0.000000 deg,	R = -90.000000 deg
};
P[2]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X = 200.0000  mm,	Y = 700.0000  mm,	Z = -650.0000  mm,
	W = -135.000000 deg,	P = 0.000000 deg,	R = -90.000000 deg
};
P[3]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X = 200.0000  mm,	Y = 650.0000  mm,	Z = -650.0000  mm,
	W = -135.000000 deg,	P = 0.000000 deg,	R = -90.000000 deg
};
P[4]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X = 200.0000  mm,	Y = 600.0000  mm,	Z = -650.0000  mm,
	W = -135.000000 deg,	P = 0.000000 deg,	R = -90.000000 deg
};
P[5]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X = 164.6447  mm,	Y = 600.0000  mm,	Z = -614.6447  mm,
	W = -135.000000 deg,	P = 0.000000 deg,	R = -90.000000 deg
};
/END
